#pragma once
// Small PNG charts (OpenCV drawing) for the eval report: lines over checkpoints, grouped bars.
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::eval {

struct Series {
  std::string name;
  std::vector<double> values;  // one per category; NaN leaves a gap
};

struct Chart {
  std::string title, y_label;
  std::vector<std::string> categories;  // x axis
  std::vector<Series> series;
  double y_min = 0, y_max = 0;  // y_max <= y_min: from the data
  bool bars = false;            // grouped bars instead of lines
};

// Charts side by side in one PNG (each 560 x 400 pixels).
Diagnostics writeCharts(const std::vector<Chart>& charts, const std::string& path);

}  // namespace tangent::eval
