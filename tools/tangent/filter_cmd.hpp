#pragma once
// `tangent filter replay`: run the filter over a recorded or scripted action sequence.
#include <ostream>
#include <string>
#include <vector>

#include "tangent/constraints/diagnostic.hpp"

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

struct ReplayOptions {
  std::string robot, constraints, config, actions, output, q0;
  double rate_hz = 0, policy_rate_hz = 0;
  bool unsafe = false;
};
// Returns the process exit code; one-line errors go to `err`, the summary to `out`.
int replay(const ReplayOptions& options, std::ostream& out, std::ostream& err);

}  // namespace tangent::tools
