#pragma once
// The scene pipeline written with Open3D 0.16, as a peer for scene_benchmark. Declared without
// any Open3D type so that scene_benchmark.cpp compiles with our warnings; the Open3D headers are
// confined to open3d_pipeline.cpp.
#include <cstdint>
#include <vector>

#include "tangent/perception/pipeline.hpp"

namespace tangent::bench {

struct Open3dBox {
  std::uint32_t id = 0;
  std::size_t points = 0;  // after voxel down-sampling and outlier removal
  double volume_m3 = 0.0;
};

// Per view and obstacle: the object's masked pixels with a valid depth, unprojected directly
// (see the .cpp for why not CreateFromDepthImage), transformed by T_base_camera; merged per object
// across views; VoxelDownSample(voxel_m); RemoveStatisticalOutliers(k, stddev);
// GetOrientedBoundingBox(). Obstacles only, in id order, like our constraint set.
std::vector<Open3dBox> runOpen3dPipeline(const perception::SceneDescription& scene,
                                         const std::vector<perception::View>& views, double voxel_m,
                                         int outlier_neighbours, double outlier_stddev);

// Open3D's OpenMP thread count for the following calls (0: the runtime's default). Returns false
// when Open3D was built without OpenMP here, so the count cannot be set.
bool setOpen3dThreads(int threads);

}  // namespace tangent::bench
