#pragma once
// The filter config file (format: tangent/filter): ATACOM parameters and the robot-specific rows
// (joint margin, self-collision pairs, link-point rows). The paper's two presets ship in
// data/filters/.

#include <string>

#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/constraints/diagnostic.hpp"
#include "tangent/constraints/rows.hpp"

namespace tangent::constraints {

struct FilterFile {
  double rate_hz = 60;
  FilterConfig filter;          // v_max/a_max left empty: filled from the robot by makeConfig()
  double velocity_scale = 1.0;  // v_max = scale * URDF velocity limits
  double deceleration_radps2 = 10;
  RowSetOptions rows;
  bool lambda_c_given = false;
};

inline constexpr const char* kFilterFormat = "tangent/filter";

Result<FilterFile> parseFilterFile(const std::string& text, const std::string& filename);
Result<FilterFile> readFilterFile(const std::string& path);

// The FilterConfig for `model` at `rate_hz` (0: the file's rate): G from the URDF limits,
// λ_c = rate unless the file gives it.
FilterConfig makeConfig(const FilterFile& file, const RobotModel& model, double rate_hz = 0);

}  // namespace tangent::constraints
