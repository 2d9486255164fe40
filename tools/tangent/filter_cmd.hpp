#pragma once
// `tangent filter replay`: run the filter over a recorded or scripted action sequence.
#include <ostream>
#include <string>
#include <vector>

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

}  // namespace tangent::tools
