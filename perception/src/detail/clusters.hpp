#pragma once
// Internal to perception/src (and its tests): connected components of a point cloud.

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace tangent::perception::internal {

// Connected components of points: cells of `cell_m`, 26-connected. Per point, the number of its
// component (0, 1, ... in the order of each component's lowest cell). Linear in the points and
// in memory order: the cells are packed keys sorted by a radix sort, and a cell's 13 forward
// neighbours lie in 5 columns (x + dx, y + dy) whose keys are the cell's key plus a constant, so
// one cursor per column walks the sorted cells once. (A hash map of cells, which this replaced,
// took seconds on the visual hull's millions of samples: every neighbour lookup missed the cache.)
std::vector<std::uint32_t> clusterLabels(const Eigen::Ref<const Eigen::Matrix3Xd>& pts, double cell_m);

}  // namespace tangent::perception::internal
