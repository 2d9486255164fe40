// Real sensor data: five Kinect-style frames of SUN3D's mit_76_studyroom (../shared/data, via
// nvblox's test data) with holes, edge noise and flying pixels. Views that overlap must agree
// once lifted and moved into the world frame with their poses, and the whole pipeline must run
// on them without trouble.
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <unordered_map>

#include "tangent/perception/images.hpp"
#include "tangent/perception/pipeline.hpp"

namespace tangent::perception {
namespace {

const std::string kData = std::string(TANGENT_SOURCE_DIR) + "/../shared/data/sun3d_studyroom/";

template <int R, int C>
Eigen::Matrix<double, R, C> readMatrixText(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  Eigen::Matrix<double, R, C> m;
  for (int r = 0; r < R; ++r)
    for (int c = 0; c < C; ++c) in >> m(r, c);
  EXPECT_TRUE(in) << path << ": expected " << R << "x" << C << " numbers";
  return m;
}

SceneCamera sun3dCamera(const std::string& frame) {
  SceneCamera cam;
  cam.model.name = frame;
  cam.model.width = 640;
  cam.model.height = 480;
  cam.model.K = readMatrixText<3, 3>(kData + "camera-intrinsics.txt");
  cam.depth_scale_m = 0.001;
  Eigen::Matrix4d T = readMatrixText<4, 4>(kData + "seq-01/frame-" + frame + ".pose.txt");
  cam.model.T_base_camera.matrix() = T;  // camera -> world: "base" is SUN3D's world here
  return cam;
}

// The whole image as one object (id 1), so that liftView lifts every reliable pixel.
View wholeImageView(const std::string& frame, std::size_t camera_index) {
  View v;
  v.camera_index = camera_index;
  v.frame = frame;
  auto depth = readDepthImage(kData + "seq-01/frame-" + frame + ".depth.png", 0.001);
  EXPECT_TRUE(depth) << depth.message();
  if (depth) v.depth = *depth;
  v.mask.width = v.depth.width;
  v.mask.height = v.depth.height;
  v.mask.ids.assign(v.depth.depth_m.size(), 1);
  return v;
}

// nearest-neighbour distances from `query` to `reference` through a uniform hash grid of cell
// size `cell`: exact for every distance below `cell` (the 27 cells around the query hold every
// point that close), reported as `cell` beyond it
std::vector<double> nearestDistances(const Eigen::Matrix3Xd& reference, const Eigen::Matrix3Xd& query, double cell) {
  struct Hash {
    std::size_t operator()(const std::array<long, 3>& k) const {
      return static_cast<std::size_t>(k[0] * 73856093L ^ k[1] * 19349663L ^ k[2] * 83492791L);
    }
  };
  auto key = [cell](const Eigen::Vector3d& p) {
    return std::array<long, 3>{static_cast<long>(std::floor(p.x() / cell)), static_cast<long>(std::floor(p.y() / cell)),
                               static_cast<long>(std::floor(p.z() / cell))};
  };
  std::unordered_map<std::array<long, 3>, std::vector<Eigen::Index>, Hash> grid;
  for (Eigen::Index i = 0; i < reference.cols(); ++i) grid[key(reference.col(i))].push_back(i);
  std::vector<double> out;
  out.reserve(static_cast<std::size_t>(query.cols()));
  for (Eigen::Index i = 0; i < query.cols(); ++i) {
    const auto k = key(query.col(i));
    double best = cell;
    for (long dx = -1; dx <= 1; ++dx)
      for (long dy = -1; dy <= 1; ++dy)
        for (long dz = -1; dz <= 1; ++dz) {
          const auto it = grid.find({k[0] + dx, k[1] + dy, k[2] + dz});
          if (it == grid.end()) continue;
          for (Eigen::Index j : it->second) best = std::min(best, (reference.col(j) - query.col(i)).norm());
        }
    out.push_back(best);
  }
  return out;
}

double median(std::vector<double> v) {
  auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

TEST(Sun3d, OverlappingFramesAgreeInTheWorldFrame) {
  PipelineOptions options;
  const auto cam0 = sun3dCamera("000000"), cam2 = sun3dCamera("000002");
  const LiftedView a = liftView(cam0, wholeImageView("000000", 0), options);
  const LiftedView b = liftView(cam2, wholeImageView("000002", 1), options);
  ASSERT_EQ(a.points.size(), 1u);
  ASSERT_EQ(b.points.size(), 1u);
  // real data: a good share of the 307,200 pixels survive holes, range and flying-pixel rejection
  EXPECT_GT(a.points[0].cols(), 150000);
  EXPECT_GT(b.points[0].cols(), 150000);
  EXPECT_GT(a.rejected_flying + b.rejected_flying, 0u);  // the edges of real depth are noisy
  // every 20th point of frame 2 against all of frame 0, both in the world frame
  Eigen::Matrix3Xd query(3, b.points[0].cols() / 20);
  for (Eigen::Index i = 0; i < query.cols(); ++i) query.col(i) = b.points[0].col(20 * i);
  const auto d = nearestDistances(a.points[0], query, 0.05);
  const double med = median(d);
  std::size_t within_2cm = 0;
  for (double x : d) within_2cm += x < 0.02 ? 1 : 0;
  std::printf("frame 000002 vs 000000: median nearest distance %.2f mm, %.1f%% within 2 cm (%zu points)\n",
              1e3 * med, 100.0 * static_cast<double>(within_2cm) / static_cast<double>(d.size()), d.size());
  EXPECT_LT(med, 0.01);
  // and the check can fail: the same frames with frame 2's pose off by 5 cm disagree
  SceneCamera wrong = cam2;
  wrong.model.T_base_camera.translation() += Eigen::Vector3d(0.05, 0, 0);
  const LiftedView c = liftView(wrong, wholeImageView("000002", 1), options);
  Eigen::Matrix3Xd query_wrong(3, c.points[0].cols() / 20);
  for (Eigen::Index i = 0; i < query_wrong.cols(); ++i) query_wrong.col(i) = c.points[0].col(20 * i);
  EXPECT_GT(median(nearestDistances(a.points[0], query_wrong, 0.05)), 0.015);
}

// All five frames through the whole pipeline, as five cameras of one scene: the floor or a desk is
// found as the dominant plane and a masked region of real, noisy depth gets a box holding all its
// inliers.
TEST(Sun3d, WholePipelineRunsOnRealDepth) {
  SceneDescription scene;
  scene.frame = "world";
  scene.root_dir = kData;
  const std::vector<std::string> frames{"000000", "000001", "000002", "000116", "000422"};
  std::vector<View> views;
  for (std::size_t i = 0; i < frames.size(); ++i) {
    scene.cameras.push_back(sun3dCamera(frames[i]));
    View v = wholeImageView(frames[i], i);
    // background everywhere except a central window, which plays an object (id 7)
    for (int y = 0; y < v.mask.height; ++y)
      for (int x = 0; x < v.mask.width; ++x)
        v.mask.ids[static_cast<std::size_t>(y * v.mask.width + x)] = (x > 260 && x < 380 && y > 180 && y < 300) ? 7 : 0;
    views.push_back(std::move(v));
  }
  PipelineOptions options;
  options.support_completion = false;  // a window of a room is not an object standing on a table
  auto r = runScenePipeline(scene, views, options);
  ASSERT_TRUE(r) << r.message();
  ASSERT_TRUE(r->table);
  EXPECT_GT(r->table_inliers, 1000u);
  EXPECT_NEAR(r->table->normal.norm(), 1.0, 1e-9);
  ASSERT_EQ(r->fits.size(), 1u);
  const auto& cloud = r->clouds.front();
  for (Eigen::Index i = 0; i < cloud.points_base.cols(); ++i)
    ASSERT_TRUE(r->fits[0].box.contains(cloud.points_base.col(i), 1e-9));
  EXPECT_TRUE(r->fits[0].box.size_m.allFinite());
}

}  // namespace
}  // namespace tangent::perception
