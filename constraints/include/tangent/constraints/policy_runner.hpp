#pragma once
// Action chunks at the policy rate -> filter steps at the control rate (constraints/README.md#the-policy-runner,
// README.md#architecture). π0 on DROID sends a chunk of 10 joint-velocity actions at 15 Hz and executes 8
// of them open loop; Octo in the air hockey task sends 16 at 12.5 Hz. The filter runs at 60 Hz …
// 1 kHz and recomputes everything every step while the policy action is held or interpolated.
//
// Timing (all times in seconds on the caller's clock): a chunk submitted with time t_c holds
// actions a_0 … a_{N-1}, a_i due at t_c + i / policy_rate_hz. At control time t the in-effect
// index is i = floor((t - t_c) · policy_rate_hz), clamped to [0, M - 1] with M = min(execute, N);
// only the first M actions of a chunk are executed. Between a_i and a_{i+1}:
//   zero-order hold: a(t) = a_i
//   linear:          a(t) = a_i + (a_{i+1} - a_i) · frac,  frac = (t - t_c) · rate - i,
//                    with a_M (when the chunk has it) as the end point of the last interval.
// After the executed window ends (t >= t_c + M / rate) the value at the window's end is held and
// the chunk ages: it is handed to the filter as issued at t_c + M / rate, so the filter's stale
// braking (FilterConfig::stale_after_s) starts once no new chunk came within stale_after_s after
// the window. A newer chunk replaces the current one as soon as its t_c is reached (a chunk whose
// t_c lies in the future waits, and a later submission replaces it); a chunk older than the current
// or the waiting one is refused. Before the first
// chunk the runner brakes (stale).
//
// Actions are joint velocities (rad/s, n per action) or, with a CartesianPolicy, Cartesian
// velocities (m/s, CartesianPolicy::dim() per action) mapped to joint velocities at the current q
// every control step. Sizes are fixed at construction; submit() and step() allocate nothing.

#include <Eigen/Core>

#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/constraints/cartesian_policy.hpp"

namespace tangent::constraints {

enum class Interpolation { kZeroOrderHold, kLinear };
const char* toString(Interpolation interpolation);

struct PolicyRunnerConfig {
  double policy_rate_hz = 15;  // spacing of the actions inside a chunk
  int chunk_size = 10;         // capacity: the most actions a chunk may hold
  int execute = 8;             // actions executed before the chunk counts as used up
  Interpolation interpolation = Interpolation::kZeroOrderHold;
};

enum class SubmitResult { kAccepted, kWrongSize, kOutOfOrder };

struct RunnerStep {
  FilterStep filter;        // the filter's status for this control step
  long chunk = -1;          // sequence number of the chunk in effect (0 = first accepted), -1 none
  int action = -1;          // index i of the in-effect action inside that chunk
  bool window_ended = false;  // past t_c + M / rate: holding while waiting for the next chunk
};

class PolicyRunner {
 public:
  // Throws std::invalid_argument for a rate that is not finite > 0, chunk_size < 1, execute < 1 or
  // execute > chunk_size, or a Cartesian policy for a different joint count. Both references must
  // outlive the runner.
  PolicyRunner(AtacomFilter& filter, PolicyRunnerConfig config, CartesianPolicy* cartesian = nullptr);

  int actionDim() const { return dim_; }
  const PolicyRunnerConfig& config() const { return config_; }

  // A chunk issued at t_chunk_s: actions is actionDim() x count (one action per column),
  // 1 <= count <= chunk_size. Values are not checked here: NaN/Inf reach step(), which rejects
  // them (zero velocity, invalid) when such an action is in effect.
  SubmitResult submit(double t_chunk_s, const Eigen::Ref<const Eigen::MatrixXd>& actions);

  // One control step at now_s with the robot state q measured at state_time_s; writes the safe
  // joint velocity (rad/s) into dq_safe. A state_time_s after now_s (beyond kFutureTolerance_s,
  // e.g. the two swapped) is stale, as is one older than stale_after_s.
  RunnerStep step(const Eigen::Ref<const Eigen::VectorXd>& q, double now_s, double state_time_s,
                  Eigen::Ref<Eigen::VectorXd> dq_safe);

  // the policy action of the last step (actionDim()) and the joint velocity it asked the filter
  // for (n, rad/s; the Cartesian mapping's output or the action itself)
  const Eigen::VectorXd& action() const { return action_; }
  const Eigen::VectorXd& jointAction() const { return dq_policy_; }

 private:
  struct Chunk {
    Eigen::MatrixXd actions;  // dim x chunk_size
    double t = 0;
    int count = 0;
    long sequence = -1;
  };
  AtacomFilter& filter_;
  PolicyRunnerConfig config_;
  CartesianPolicy* cartesian_;
  int dim_;
  Chunk chunks_[2];
  int current_ = -1, pending_ = -1;  // indices into chunks_
  long next_sequence_ = 0;
  Eigen::VectorXd action_, dq_policy_;
};

}  // namespace tangent::constraints
