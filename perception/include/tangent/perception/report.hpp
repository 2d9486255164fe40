#pragma once
// What a scene run shows a person: per-camera overlays (mask outlines and projected box edges on
// the colour image, or on a depth colour map), a binary PLY with the fused clouds, boxes and the
// table, and a summary table.

#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"
#include "tangent/perception/pipeline.hpp"

namespace tangent::perception {

// One row per object with points: object, id, role, points, views, size (mm), volume (litres),
// support completion.
std::string summaryTable(const SceneResult& result);

struct ReportFiles {
  std::vector<std::string> overlays;  // DIR/overlay_<camera>_<frame>.png
  std::string cloud_ply;              // DIR/scene.ply
  std::string summary;                // DIR/summary.txt
};

// Creates DIR if needed. Errors name the file that could not be written.
Result<ReportFiles> writeReport(const std::string& dir, const SceneDescription& scene,
                                const std::vector<View>& views, const SceneResult& result);

}  // namespace tangent::perception
