#pragma once
// `tangent view`: one self-contained HTML file per page (tools/view/README.md), drawn by three.js
// inlined with the data, so it opens anywhere without network access.
//   scene:  the fused clouds per object, the boxes (points / points+silhouette / hull drawn apart),
//           the table patch, the workspace, the cameras as frusta; click an object for its summary row
//   robot:  the link meshes and the sphere cover at a configuration; hover a link for its coverage
//   replay: the robot along a replay CSV (filter replay, live, eval) with a time slider, the policy's
//           and the safe joint velocities, the touching rows' constraint values and the status
//           over time, the rows touching at the current step highlighted in 3D
#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/constraints/constraint_set.hpp"
#include "tangent/constraints/robot_model.hpp"
#include "tangent/constraints/sphere_cover.hpp"
#include "tangent/core/diagnostic.hpp"
#include "tangent/perception/pipeline.hpp"

namespace tangent::view {

struct PageLimits {
  std::size_t cloud_points = 250000;   // all objects together, decimated evenly per object
  std::size_t link_triangles = 20000;  // per link mesh, vertex clustering beyond
  std::size_t replay_frames = 2000;    // replay steps kept (every n-th), the last always
};

// A scene run (tangent scene): its clouds, boxes, table, workspace and cameras.
Result<std::string> scenePage(const perception::SceneDescription& scene, const perception::SceneResult& result,
                              const PageLimits& limits = {});

// A robot and its sphere cover at q; `stats` per link (scoreCover) shown on hover when given.
Result<std::string> robotPage(const constraints::RobotModel& model, const constraints::SphereCover& cover,
                              const Eigen::VectorXd& q, const std::vector<constraints::LinkCoverStats>& stats,
                              const PageLimits& limits = {});

// A replay CSV (columns t, q_0..q_{n-1}; a_*, dq_*, status when present) of `filter`'s robot among
// `scene`'s constraints: the rows are re-evaluated at every kept step.
Result<std::string> replayPage(const std::string& csv_path, const constraints::RobotModel& model,
                               const constraints::SphereCover& cover, const constraints::ConstraintSet& scene,
                               const constraints::AtacomFilter& filter, const PageLimits& limits = {});

// Writes the page atomically.
Diagnostics savePage(const std::string& html, const std::string& path);

}  // namespace tangent::view
