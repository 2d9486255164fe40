#include "tangent/constraints/policy_runner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tangent::constraints {

const char* toString(Interpolation interpolation) {
  return interpolation == Interpolation::kLinear ? "linear" : "zoh";
}

PolicyRunner::PolicyRunner(AtacomFilter& filter, PolicyRunnerConfig config, CartesianPolicy* cartesian)
    : filter_(filter), config_(config), cartesian_(cartesian), dim_(cartesian ? cartesian->dim() : filter.dof()) {
  if (!(std::isfinite(config_.policy_rate_hz) && config_.policy_rate_hz > 0))
    throw std::invalid_argument("policy runner: the policy rate must be finite and > 0");
  if (config_.chunk_size < 1 || config_.execute < 1 || config_.execute > config_.chunk_size)
    throw std::invalid_argument("policy runner: need 1 <= execute <= chunk_size, got execute " +
                                std::to_string(config_.execute) + " of " + std::to_string(config_.chunk_size));
  if (cartesian && cartesian->dof() != filter.dof())
    throw std::invalid_argument("policy runner: the Cartesian policy is for another robot");
  for (Chunk& c : chunks_) c.actions.setZero(dim_, config_.chunk_size);
  action_.setZero(dim_);
  dq_policy_.setZero(filter.dof());
}

SubmitResult PolicyRunner::submit(double t_chunk_s, const Eigen::Ref<const Eigen::MatrixXd>& actions) {
  if (actions.rows() != dim_ || actions.cols() < 1 || actions.cols() > config_.chunk_size)
    return SubmitResult::kWrongSize;
  // never go back in time; a newer waiting chunk supersedes an older one. A NaN time is accepted
  // here (comparisons are false) and rejected by step() once it is in effect.
  if ((current_ >= 0 && t_chunk_s < chunks_[current_].t) || (pending_ >= 0 && t_chunk_s < chunks_[pending_].t))
    return SubmitResult::kOutOfOrder;
  const int slot = current_ == 0 ? 1 : 0;  // the slot that is not in effect
  Chunk& c = chunks_[slot];
  c.actions.leftCols(actions.cols()) = actions;
  c.t = t_chunk_s;
  c.count = static_cast<int>(actions.cols());
  c.sequence = next_sequence_++;
  pending_ = slot;
  return SubmitResult::kAccepted;
}

RunnerStep PolicyRunner::step(const Eigen::Ref<const Eigen::VectorXd>& q, double now_s, double state_time_s,
                              Eigen::Ref<Eigen::VectorXd> dq_safe) {
  RunnerStep out;
  if (!std::isfinite(now_s)) {
    out.filter = filter_.reject(dq_safe);
    return out;
  }
  // the pending chunk takes over once it is due (or at once when its time is not a number, so that
  // the NaN is reported instead of silently waiting forever)
  if (pending_ >= 0 && !(chunks_[pending_].t > now_s)) {
    current_ = pending_;
    pending_ = -1;
  }
  StepTimes times;
  times.now_s = now_s;
  times.state_time_s = state_time_s;
  if (current_ < 0) {
    // nothing to execute yet: brake as for a stale action (the filter still enforces the rows)
    action_.setZero();
    dq_policy_.setZero();
    times.action_time_s = now_s - filter_.config().stale_after_s - 1;
    out.filter = filter_.step(q, dq_policy_, times, dq_safe);
    return out;
  }
  const Chunk& c = chunks_[current_];
  out.chunk = c.sequence;
  if (!std::isfinite(c.t)) {
    out.filter = filter_.reject(dq_safe);
    return out;
  }
  const int executed = std::min(config_.execute, c.count);
  // a hair of slack so that a control tick landing on an action's due time (in exact arithmetic)
  // picks that action despite rounding
  const double phase = (now_s - c.t) * config_.policy_rate_hz + 1e-9;
  const double window = static_cast<double>(executed);
  int i;
  double frac = 0;
  if (phase >= window) {
    out.window_ended = true;
    // hold the window's end value: a_{M-1} (ZOH), or a_M where linear interpolation arrived
    const bool to_next = config_.interpolation == Interpolation::kLinear && executed < c.count;
    i = to_next ? executed : executed - 1;
    action_ = c.actions.col(i);
    i = executed - 1;
  } else {
    i = std::max(0, static_cast<int>(std::floor(phase)));
    action_ = c.actions.col(i);
    frac = std::clamp(phase - 1e-9 - i, 0.0, 1.0);
    if (config_.interpolation == Interpolation::kLinear && i + 1 < c.count && frac > 0)
      action_ += frac * (c.actions.col(i + 1) - c.actions.col(i));
  }
  out.action = i;
  // the chunk counts as issued now while its window lasts, then ages from the window's end
  const double window_end = c.t + window / config_.policy_rate_hz;
  times.action_time_s = std::min(now_s, window_end);
  if (cartesian_) {
    if (!cartesian_->map(q, action_, dq_policy_)) {
      out.filter = filter_.reject(dq_safe);
      return out;
    }
  } else {
    dq_policy_ = action_;
  }
  out.filter = filter_.step(q, dq_policy_, times, dq_safe);
  return out;
}

}  // namespace tangent::constraints
