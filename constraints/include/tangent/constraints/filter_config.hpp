#pragma once
// The filter config file (format: tangent/filter): ATACOM parameters and the robot-specific rows
// (joint margin, self-collision pairs, link-point rows). The paper's two presets ship in
// data/filters/.

#include <string>

#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/core/diagnostic.hpp"
#include "tangent/constraints/rows.hpp"

namespace tangent::constraints {

struct FilterFile {
  double rate_hz = 60;
  FilterConfig filter;          // v_max/a_max left empty: filled from the robot by makeConfig()
  double velocity_scale = 1.0;  // v_max = scale * URDF velocity limits
  double deceleration_radps2 = 10;
  RowSetOptions rows;            // self_collision_pairs: the explicit `pairs` only
  // self_collision.srdf resolved against the filter file's folder ("" when absent); rowOptions()
  // derives the pairs from it
  std::string self_collision_srdf;
  bool lambda_c_given = false;
};

inline constexpr const char* kFilterFormat = "tangent/filter";

Result<FilterFile> parseFilterFile(const std::string& text, const std::string& filename);
Result<FilterFile> readFilterFile(const std::string& path);

// The RowSetOptions of the file for `model` and `cover`: the explicit self-collision pairs plus,
// with self_collision.srdf, every non-adjacent pair of sphere-carrying links the SRDF does not
// disable (selfCollisionPairs()); SRDF errors carry its file and line.
Result<RowSetOptions> rowOptions(const FilterFile& file, const RobotModel& model, const SphereCover& cover);

// The FilterConfig for `model` at `rate_hz` (0: the file's rate): G from the URDF limits,
// λ_c = rate unless the file gives it. Not checked here: AtacomFilter::create() validates it.
FilterConfig makeConfig(const FilterFile& file, const RobotModel& model, double rate_hz = 0);

// Every problem of `config` for an arm with `dof` joints, one Diagnostic per field, its key the
// field ("dt_s", "atacom.tau", "beta_scene", "v_max", "guard_gamma", ...) and its message the rule
// with the value found ("must be in (0, 1), got 1"; "has 6 entries, the robot has 7 joints").
// Empty v_max / a_max pass (AtacomFilter::create() fills them). The rules: dt_s, every β,
// atacom.slack_velocity, atacom.lambda_c and stale_after_s finite > 0; atacom.tau in (0, 1);
// guard_gamma in [0, 1); guard_curvature finite >= 0; v_max and a_max dof entries, each finite > 0.
Diagnostics validate(const FilterConfig& config, int dof);

}  // namespace tangent::constraints
