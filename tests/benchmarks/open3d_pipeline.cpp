// Open3D 0.16 peer of runScenePipeline (see open3d_pipeline.hpp). Compiled on its own, with
// Open3D's headers as system headers: they do not pass our -Wshadow/-Wpedantic -Werror set.
#include "open3d_pipeline.hpp"

#include <open3d/geometry/BoundingVolume.h>
#include <open3d/geometry/PointCloud.h>

#ifdef TANGENT_BENCH_OPENMP
#include <omp.h>
#endif

#include <map>
#include <memory>

namespace tangent::bench {

bool setOpen3dThreads(int threads) {
#ifdef TANGENT_BENCH_OPENMP
  omp_set_num_threads(threads > 0 ? threads : omp_get_num_procs());
  return true;
#else
  (void)threads;
  return false;
#endif
}

std::vector<Open3dBox> runOpen3dPipeline(const perception::SceneDescription& scene,
                                         const std::vector<perception::View>& views, double voxel_m,
                                         int outlier_neighbours, double outlier_stddev) {
  // Points are built directly rather than with PointCloud::CreateFromDepthImage: that takes a
  // pinhole intrinsic only (front_top has plumb-bob distortion), would need one masked depth copy
  // per view and object, and scans every pixel of each copy. Building them here is the cheaper
  // of the two for Open3D and puts the same camera points into both pipelines: the masked pixel,
  // unprojected through the same CameraModel (undistorting), in metres.
  std::map<std::uint32_t, std::shared_ptr<open3d::geometry::PointCloud>> clouds;
  for (const auto& o : scene.objects)
    if (o.role == perception::ObjectRole::kObstacle) clouds[o.id] = std::make_shared<open3d::geometry::PointCloud>();
  for (const auto& view : views) {
    const auto& camera = scene.cameras[view.camera_index].model;
    std::map<std::uint32_t, open3d::geometry::PointCloud> in_camera;
    for (int v = 0; v < view.depth.height; ++v)
      for (int u = 0; u < view.depth.width; ++u) {
        const std::uint32_t id = view.mask.at(u, v);
        const float z = view.depth.at(u, v);
        if (id == 0 || !(z > 0) || clouds.count(id) == 0) continue;
        in_camera[id].points_.push_back(camera.unproject(Eigen::Vector2d(u, v), z));
      }
    // transform by T_base_camera, merge per object across views
    for (auto& [id, cloud] : in_camera) {
      cloud.Transform(camera.T_base_camera.matrix());
      *clouds[id] += cloud;
    }
  }
  std::vector<Open3dBox> boxes;
  for (const auto& [id, cloud] : clouds) {
    Open3dBox box;
    box.id = id;
    if (cloud->points_.size() < 4) {
      boxes.push_back(box);
      continue;
    }
    const auto down = cloud->VoxelDownSample(voxel_m);
    const auto [clean, kept] =
        down->RemoveStatisticalOutliers(static_cast<std::size_t>(outlier_neighbours), outlier_stddev);
    (void)kept;
    box.points = clean->points_.size();
    box.volume_m3 = clean->GetOrientedBoundingBox().Volume();
    boxes.push_back(box);
  }
  return boxes;
}

}  // namespace tangent::bench
