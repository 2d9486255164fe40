#include "tangent/constraints/atacom_filter.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "tangent/constraints/filter_config.hpp"

namespace tangent::constraints {

const char* toString(FilterStatus status) {
  switch (status) {
    case FilterStatus::kOk: return "ok";
    case FilterStatus::kScaled: return "scaled";
    case FilterStatus::kInfeasible: return "infeasible";
    case FilterStatus::kInvalid: return "invalid";
    case FilterStatus::kStale: return "stale";
  }
  return "?";
}

Result<AtacomFilter> AtacomFilter::create(RowSet rows, FilterConfig config) {
  const int n = rows.dof();
  // the documented defaults for the two per-joint vectors, and only for empty ones: a wrong size
  // is an error (the URDF limits are finite and > 0: RobotModel checks them)
  if (config.v_max.size() == 0) config.v_max = rows.velocityLimits();
  if (config.a_max.size() == 0) config.a_max = Eigen::VectorXd::Constant(n, kDefaultDeceleration_radps2);
  if (Diagnostics errors = validate(config, n); !errors.empty()) return errors;
  return AtacomFilter(std::move(rows), std::move(config));
}

AtacomFilter::AtacomFilter(RowSet rows, FilterConfig config)
    : rows_(std::move(rows)), config_(std::move(config)), core_(rows_.dof(), rows_.rows()) {
  const int n = rows_.dof(), m = rows_.rows();
  k_.setZero(m);
  psi_.setZero(m);
  beta_.resize(m);
  for (int i = 0; i < m; ++i) {
    switch (rows_.type(i)) {
      case RowType::kJointLimit: beta_[i] = config_.beta_joint; break;
      case RowType::kSelfCollision: beta_[i] = config_.beta_self; break;
      case RowType::kLinkPoint: beta_[i] = config_.beta_point; break;
      default: beta_[i] = config_.beta_scene; break;
    }
  }
  J_.setZero(m, n);
  u_rfm_.setZero(n);
  u_aux_.setZero(n);
  u_tan_.setZero(n);
  u_.setZero(n);
  dq_.setZero(n);
  dq_unscaled_.setZero(n);
  Jdq_.setZero(m);
  Jtan_.setZero(m);
  dq_corr_.setZero(n);
  dq_tan_.setZero(n);
  previous_.setZero(n);
  touching_.reserve(static_cast<std::size_t>(m));
}

FilterStep AtacomFilter::reject(Eigen::Ref<Eigen::VectorXd> dq_safe) {
  FilterStep out;
  if (dq_safe.size() == rows_.dof()) dq_safe.setZero();
  previous_.setZero();
  touching_.clear();
  out.status = FilterStatus::kInvalid;
  out.scale = 0;
  return out;
}

SnapshotProblem AtacomFilter::setSnapshot(const ConstraintSnapshot& snapshot, int* bad_slot) {
  if (!std::isfinite(snapshot.capture_time_s)) return SnapshotProblem::kNotFinite;
  const SnapshotProblem problem = rows_.setLiveBoxes(snapshot.boxes, bad_slot);
  if (problem != SnapshotProblem::kOk) return problem;
  has_snapshot_ = true;
  capture_time_s_ = snapshot.capture_time_s;
  untracked_ = snapshot.untracked;
  return SnapshotProblem::kOk;
}

FilterStep AtacomFilter::step(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq_policy,
                              const StepTimes& times, Eigen::Ref<Eigen::VectorXd> dq_safe) {
  FilterStep out;
  const int n = rows_.dof(), m = rows_.rows();
  const double now = times.now_s, action_time = times.action_time_s, state_time = times.state_time_s;
  // NaN/Inf anywhere in the inputs: zero velocity, never propagate (constraints/README.md#invalid-input)
  if (q.size() != n || dq_policy.size() != n || dq_safe.size() != n || !q.allFinite() || !dq_policy.allFinite() ||
      !std::isfinite(now) || !std::isfinite(action_time) || !std::isfinite(state_time)) {
    return reject(dq_safe);
  }
  // stale input (too old, or dated in the future beyond clock rounding): the action becomes a
  // brake ramp toward zero within the deceleration limit, and still goes through the filter so
  // the constraints keep holding while stopping
  const double action_age = now - action_time, state_age = now - state_time;
  auto tooOld = [&](double age, double limit) { return age > limit || age < -kFutureTolerance_s; };
  if (tooOld(action_age, config_.stale_after_s)) out.stale_inputs |= kStaleAction;
  if (tooOld(state_age, config_.stale_after_s)) out.stale_inputs |= kStaleState;
  if (rows_.liveCapacity() > 0) {
    // constraints/README.md#live-boxes-and-stale-perception: trusted up to perception_trust_s
    // (boxes moved along their velocities), then grown by the furthest an object can have moved
    // since; the growth stops at the brake age, so that a dead camera leaves the arm braked
    // rather than pushed around by an ever larger box
    const double age = has_snapshot_ ? now - capture_time_s_ : std::numeric_limits<double>::infinity();
    if (!has_snapshot_ || tooOld(age, config_.perception_brake_s)) out.stale_inputs |= kStalePerception;
    // an obstacle without a slot is in no row: nothing keeps the arm off it
    if (has_snapshot_ && untracked_ != 0) out.stale_inputs |= kPerceptionIncomplete;
    const double a = has_snapshot_ ? std::clamp(age, 0.0, config_.perception_brake_s) : 0.0;
    LiveTiming timing;
    timing.extrapolate_s = std::min(a, config_.perception_trust_s);
    timing.inflation_m = config_.object_speed_max_mps * std::max(0.0, a - config_.perception_trust_s);
    timing.inflation_rate_mps =
        age > config_.perception_trust_s && age <= config_.perception_brake_s ? config_.object_speed_max_mps : 0.0;
    timing.drift = age <= config_.perception_trust_s;
    rows_.setLiveTiming(timing);
    out.perception_age_s = age;
    out.perception_inflation_m = timing.inflation_m;
  }
  const bool stale = out.stale_inputs != 0;
  if (stale) {
    for (int j = 0; j < n; ++j) {
      const double step = config_.a_max[j] * config_.dt_s;
      dq_[j] = previous_[j] > 0 ? std::max(0.0, previous_[j] - step) : std::min(0.0, previous_[j] + step);
    }
    u_rfm_ = dq_.cwiseQuotient(config_.v_max);
  } else {
    u_rfm_ = dq_policy.cwiseQuotient(config_.v_max);
  }
  rows_.evaluate(q, k_, J_, psi_);
  if (!k_.allFinite() || !J_.allFinite() || !psi_.allFinite()) {
    return reject(dq_safe);
  }
  Eigen::Index arg = 0;
  out.k_max = m ? k_.maxCoeff(&arg) : -std::numeric_limits<double>::infinity();
  out.k_max_row = m ? static_cast<int>(arg) : -1;
  // touching rows (k > -τ): all of them in row order, and the closest kCapacity in the status,
  // kept sorted by insertion (the list is short; no allocation either way)
  touching_.clear();
  auto& listed = out.touching_rows;
  for (int i = 0; i < m; ++i) {
    if (!(k_[i] > -config_.atacom.tau)) continue;
    touching_.push_back(i);
    int at = listed.count;
    if (at == TouchingRows::kCapacity) {
      if (!(k_[i] > listed.k[at - 1])) continue;
      --at;  // the smallest listed entry drops out
    } else {
      ++listed.count;
    }
    for (; at > 0 && listed.k[at - 1] < k_[i]; --at) {
      listed.row[at] = listed.row[at - 1];
      listed.k[at] = listed.k[at - 1];
    }
    listed.row[at] = i;
    listed.k[at] = k_[i];
  }
  out.touching = static_cast<int>(touching_.size());

  core_.solve(k_, J_, psi_, config_.v_max, beta_, u_rfm_, config_.atacom, u_aux_, u_tan_);
  dq_unscaled_ = (u_aux_ + u_tan_).cwiseProduct(config_.v_max);
  double saturation = 1;
  const int saturated = saturate(u_aux_, u_tan_, u_, &saturation);
  dq_ = u_.cwiseProduct(config_.v_max);
  if (stale) {
    // the filter may bend the ramp slightly (B_q is close to, not exactly, I); keep it within the
    // deceleration limit. Only the guard below may still stop harder, for safety.
    for (int j = 0; j < n; ++j) {
      const double step = config_.a_max[j] * config_.dt_s;
      dq_[j] = std::clamp(dq_[j], previous_[j] - step, previous_[j] + step);
    }
  }

  // discrete-time guard (constraints/README.md#the-discrete-time-guard), on the tangential part only so that error correction
  // always acts: the largest s in [0, 1] such that every row, predicted to second order, keeps
  //   k + dt (J (q̇_corr + s q̇_tan) + ψ) + ½ L (dt |q̇|)^2 <= max(k, (1 - γ) k)
  // with L the rows' curvature bound (|q̇| taken at s = 1, which is conservative). The linear
  // prediction alone overshoots by the curvature term once per approach (seen: 1.1e-3 at 50 Hz).
  double s = 1;
  if (config_.guard_gamma > 0 && m) {
    const bool aux_outside = saturated == 2;  // u_aux alone left the box: all of u was scaled
    if (aux_outside) {
      dq_corr_ = dq_;
    } else {
      dq_corr_ = u_aux_.cwiseProduct(config_.v_max);
    }
    dq_tan_ = dq_ - dq_corr_;
    Jdq_.noalias() = J_ * dq_corr_;
    Jtan_.noalias() = J_ * dq_tan_;
    const double dt = config_.dt_s;
    const double curvature = 0.5 * config_.guard_curvature * dt * dt * dq_.squaredNorm();
    for (int i = 0; i < m; ++i) {
      if (!(Jtan_[i] > 0)) continue;  // the tangential motion does not approach this row
      const double bound = k_[i] < 0 ? (1 - config_.guard_gamma) * k_[i] : k_[i];
      const double room = bound - k_[i] - dt * (Jdq_[i] + std::max(psi_[i], 0.0)) - curvature;
      s = std::min(s, std::max(0.0, room / (dt * Jtan_[i])));
    }
    dq_ = dq_corr_ + s * dq_tan_;
  }
  if (!dq_.allFinite()) {  // cannot happen with finite inputs; kept as the last line of defence
    return reject(dq_safe);
  }
  dq_safe = dq_;
  previous_ = dq_;
  // what was applied, and why (FilterStep)
  const double unscaled = dq_unscaled_.norm();
  out.scale = unscaled > 0 ? dq_.norm() / unscaled : 1.0;
  out.saturation_scale = saturation;
  out.guard_scale = s;
  out.bq_sigma_max = 1 / core_.sigmaMin();
  out.touching_sigma_min = core_.touchingSigmaMin();
  out.over_constrained = out.touching > n;
  if (stale) {
    out.status = FilterStatus::kStale;
  } else if (out.k_max > config_.atacom.tau) {
    out.status = FilterStatus::kInfeasible;  // in violation: the output is the error correction
  } else if (saturated || s < 1) {
    out.status = FilterStatus::kScaled;
  }
  return out;
}

}  // namespace tangent::constraints
