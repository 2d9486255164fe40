#pragma once
// `tangent filter replay`: run the filter over a recorded or scripted action sequence.
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "robot_cmd.hpp"
#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/constraints/cartesian_policy.hpp"
#include "tangent/constraints/constraint_set.hpp"
#include "tangent/constraints/policy_runner.hpp"
#include "tangent/core/diagnostic.hpp"

namespace tangent::tools {

// An actions CSV: header `t,a_0,...,a_{n-1}` (joint velocities) or `t,vx,vy` (Cartesian
// end-effector velocity in the base frame); times strictly increasing.
struct ActionTable {
  bool cartesian = false;
  std::vector<double> t;
  std::vector<std::vector<double>> a;
};
// `dof` is the robot's joint count (a joint table must have dof action columns).
Result<ActionTable> readActions(const std::string& path, int dof);

// The CSV rows are the policy's actions at the policy rate (--policy-rate, else the rows' mean
// spacing). They reach the filter through a PolicyRunner: chunk k holds rows k·execute ...
// k·execute + chunk - 1 and is issued at row k·execute's time. The default (chunk 0) is a chunk of
// the row and its successor with one executed: the newest row is held (zoh) or interpolated
// toward the next one (linear).
struct ReplayOptions {
  std::string robot, constraints, config, actions, output, q0;
  double rate_hz = 0, policy_rate_hz = 0;
  int chunk = 0, execute = 0;      // 0: the default above; execute 0 with a chunk: all of it
  std::string interpolate = "zoh";  // zoh | linear
  bool unsafe = false;
};
// Returns the process exit code; one-line errors go to `err`, the summary to `out`.
int replay(const ReplayOptions& options, std::ostream& out, std::ostream& err);

// The robot (with its sphere cover) and the filter for `scene`, as `filter replay` and `live`
// build them: the filter config (or the built-in defaults), the robot config's scene_links unless
// the filter config gives them, `live_boxes` live box slots, at `rate_hz` (0: the config's).
struct FilterSetup {
  LoadedRobot robot;
  std::unique_ptr<constraints::AtacomFilter> filter;
};
// Errors: one line per problem, each naming its file (or the filter config) and key.
Result<FilterSetup> setupFilter(const std::string& robot, const std::string& config, const constraints::ConstraintSet& scene,
                                double rate_hz, int live_boxes = 0);
// The same for a robot already loaded (the Python module builds one from its own objects):
// `scene_links` are the robot config's (used unless the filter config gives its own).
Result<FilterSetup> setupFilter(LoadedRobot robot, const std::optional<std::vector<std::string>>& scene_links,
                                const std::string& config, const constraints::ConstraintSet& scene, double rate_hz,
                                int live_boxes = 0);

class ActionFeed;
// --q0 (checked against the model) and the actions CSV as a feed for `filter`: what both
// `filter replay` and `live` take from the command line; errors are one line each
Result<std::pair<Eigen::VectorXd, ActionFeed>> loadPolicyInput(const ReplayOptions& options, constraints::AtacomFilter& filter,
                                                                const constraints::RobotModel& model);

// The actions CSV fed to a filter through a PolicyRunner, chunk by chunk, as ReplayOptions
// describes (chunk, execute, policy rate, interpolation).
class ActionFeed {
 public:
  // `filter` and `model` must outlive the feed
  static Result<ActionFeed> create(ActionTable actions, const ReplayOptions& options, constraints::AtacomFilter& filter,
                                   const constraints::RobotModel& model);
  // submits every chunk issued at or before t, then one runner step
  constraints::RunnerStep step(const Eigen::VectorXd& q, double t, Eigen::VectorXd& dq);
  const Eigen::VectorXd& jointAction() const { return runner_->jointAction(); }
  double start() const { return t_policy_.front(); }
  double end() const { return end_; }
  double policyRate() const { return policy_rate_; }
  const constraints::PolicyRunnerConfig& config() const { return runner_->config(); }
  long chunks() const { return chunks_; }

 private:
  ActionFeed() = default;
  ActionTable actions_;
  std::vector<double> t_policy_;
  double policy_rate_ = 0, end_ = 0;
  std::unique_ptr<constraints::CartesianPolicy> cartesian_;
  std::unique_ptr<constraints::PolicyRunner> runner_;
  Eigen::MatrixXd chunk_;
  std::size_t next_ = 0, stride_ = 1;
  long chunks_ = 0;
};

}  // namespace tangent::tools
