#include "tangent/perception/pipeline.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "../common/seeded_random.hpp"
#include "scene_fixture.hpp"

namespace tangent::perception {
namespace {

using test::blockView;
using test::downCamera;
using test::oneCameraScene;

// Eigen's == needs equal sizes
bool sameMatrix(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() && a == b;
}

// Options from the API are checked as the CLI's flags are: NaN, infinities and out-of-range
// values are refused with the option's name, before any work.
TEST(Pipeline, BadOptionsAreRefusedByName) {
  EXPECT_TRUE(checkPipelineOptions(PipelineOptions{}).empty());
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<std::pair<const char*, double PipelineOptions::*>> reals = {
      {"depth_min_m", &PipelineOptions::depth_min_m},
      {"orientation_keep", &PipelineOptions::orientation_keep},
      {"depth_max_m", &PipelineOptions::depth_max_m},
      {"discontinuity_abs_m", &PipelineOptions::discontinuity_abs_m},
      {"discontinuity_rel", &PipelineOptions::discontinuity_rel},
      {"consistency_depth_abs_m", &PipelineOptions::consistency_depth_abs_m},
      {"consistency_depth_rel", &PipelineOptions::consistency_depth_rel},
      {"table_band_m", &PipelineOptions::table_band_m},
      {"cluster_cell_m", &PipelineOptions::cluster_cell_m},
      {"cluster_min_share", &PipelineOptions::cluster_min_share},
      {"min_depth_share", &PipelineOptions::min_depth_share},
      {"hull_step_m", &PipelineOptions::hull_step_m},
      {"silhouette_dilate_px", &PipelineOptions::silhouette_dilate_px},
      {"voxel_m", &PipelineOptions::voxel_m},
      {"outlier_stddev", &PipelineOptions::outlier_stddev},
      {"plane_threshold_m", &PipelineOptions::plane_threshold_m},
      {"min_thickness_m", &PipelineOptions::min_thickness_m},
      {"support_gap_m", &PipelineOptions::support_gap_m},
      {"free_space_fraction", &PipelineOptions::free_space_fraction},
      {"support_depth_m", &PipelineOptions::support_depth_m},
      {"clearance_m", &PipelineOptions::clearance_m}};
  const auto keys = [](const Diagnostics& d) {
    std::vector<std::string> out;
    for (const auto& e : d) out.push_back(e.key);
    return out;
  };
  for (const auto& [name, member] : reals)
    for (const double bad : {nan, inf, -inf}) {
      PipelineOptions o;
      o.*member = bad;
      const auto d = checkPipelineOptions(o);
      ASSERT_FALSE(d.empty()) << name << " = " << bad;
      EXPECT_EQ(d.front().key, name) << name << " = " << bad;
    }
  // negatives where a size is meant; the table band may be negative (below the plane)
  for (const auto& [name, member] : reals) {
    PipelineOptions o;
    o.*member = -0.5;
    EXPECT_EQ(checkPipelineOptions(o).empty(), std::string(name) == "table_band_m") << name;
  }
  const std::vector<std::pair<const char*, int PipelineOptions::*>> ints = {
      {"erode_px", &PipelineOptions::erode_px},
      {"depth_median_px", &PipelineOptions::depth_median_px},
      {"consistency_mask_px", &PipelineOptions::consistency_mask_px},
      {"hull_mask_px", &PipelineOptions::hull_mask_px},
      {"hull_stride_px", &PipelineOptions::hull_stride_px},
      {"silhouette_min_component_px", &PipelineOptions::silhouette_min_component_px},
      {"outlier_neighbours", &PipelineOptions::outlier_neighbours},
      {"background_stride_px", &PipelineOptions::background_stride_px},
      {"object_stride_px", &PipelineOptions::object_stride_px},
      {"object_border_px", &PipelineOptions::object_border_px},
      {"threads", &PipelineOptions::threads}};
  for (const auto& [name, member] : ints) {
    PipelineOptions o;
    o.*member = -1;
    EXPECT_EQ(keys(checkPipelineOptions(o)), std::vector<std::string>{name});
  }
  PipelineOptions o;
  o.hull_stride_px = 0;  // a stride of 0 would cast no rays
  EXPECT_EQ(keys(checkPipelineOptions(o)), std::vector<std::string>{"hull_stride_px"});
  o = {};
  o.object_stride_px = 0;  // and one of 0 would lift nothing
  EXPECT_EQ(keys(checkPipelineOptions(o)), std::vector<std::string>{"object_stride_px"});
  o = {};
  o.depth_max_m = 0.05;  // below depth_min_m
  EXPECT_EQ(keys(checkPipelineOptions(o)), std::vector<std::string>{"depth_max_m"});
  o = {};
  o.table = constraints::Plane{"table", Eigen::Vector3d(0, 0, 2), 0.0};
  EXPECT_EQ(keys(checkPipelineOptions(o)), std::vector<std::string>{"table.normal"});
  o = {};
  o.workspace = constraints::Workspace{Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, -1, 1)};
  EXPECT_EQ(keys(checkPipelineOptions(o)), std::vector<std::string>{"workspace"});
  // and the pipeline refuses them before any work, with the key under options.
  o = {};
  o.voxel_m = nan;
  const auto scene = oneCameraScene();
  const auto result = runScenePipeline(scene, {}, o);
  ASSERT_FALSE(result);
  EXPECT_NE(result.message().find("options.voxel_m"), std::string::npos) << result.message();
}

TEST(Pipeline, LiftsPixelsThroughThePinholeModelIntoTheBaseFrame) {
  const auto cam = downCamera();
  PipelineOptions o;
  o.erode_px = 0;
  o.discontinuity_abs_m = 1.0;  // keep the block's edge pixels: this test counts them
  const View view = blockView(cam, 60, 100, 40, 80, 0.1);
  const LiftedView lifted = liftView(cam, view, o);
  ASSERT_EQ(lifted.ids, std::vector<std::uint32_t>{1});
  EXPECT_EQ(lifted.mask_pixels, std::vector<std::size_t>{40 * 40});
  ASSERT_EQ(lifted.points[0].cols(), 40 * 40);
  // every object point lies on the block's top (z = 0.1) and re-projects onto its own pixel
  for (Eigen::Index i = 0; i < lifted.points[0].cols(); ++i) {
    const Eigen::Vector3d p = lifted.points[0].col(i);
    EXPECT_NEAR(p.z(), 0.1, 1e-6);
    const auto px = cam.model.project(cam.model.T_base_camera.inverse() * p);
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->x() - std::round(px->x()), 0.0, 1e-6);
    EXPECT_GE(px->x(), 60 - 1e-6);
    EXPECT_LT(px->x(), 100);
  }
  // the table, sub-sampled every third pixel, at z = 0 (block pixels excluded)
  EXPECT_GT(lifted.background.cols(), 100);
  EXPECT_LT(lifted.background.row(2).cwiseAbs().maxCoeff(), 1e-6);
}

TEST(Pipeline, LiftingUndistortsPixelCoordinates) {
  auto cam = downCamera();
  cam.model.distortion_model = calib::DistortionModel::kPlumbBob;
  cam.model.distortion = {-0.2, 0.05, 0.001, -0.001, 0.0};
  PipelineOptions o;
  o.erode_px = 0;
  o.discontinuity_abs_m = 1.0;  // the block edge is not what this test is about
  const View view = blockView(cam, 0, 160, 0, 120, 0.2);
  const LiftedView lifted = liftView(cam, view, o);
  ASSERT_EQ(lifted.points.size(), 1u);
  double worst = 0;
  for (Eigen::Index i = 0; i < lifted.points[0].cols(); i += 7) {
    const Eigen::Vector3d p_camera = cam.model.T_base_camera.inverse() * lifted.points[0].col(i);
    EXPECT_NEAR(p_camera.z(), 0.8, 1e-6);
    const auto px = cam.model.project(p_camera);
    ASSERT_TRUE(px);
    worst = std::max(worst, std::abs(px->x() - std::round(px->x())) + std::abs(px->y() - std::round(px->y())));
  }
  EXPECT_LT(worst, 1e-4);
}

// A fisheye camera looking down: every lifted point lies on the block top and re-projects onto
// its own pixel; pixels whose ray is 90 degrees or more off the axis (the image corners of this
// equidistant lens) are dropped as out of range, not lifted to NaN.
TEST(Pipeline, LiftingThroughAFisheyeModel) {
  auto cam = downCamera();
  cam.model.distortion_model = calib::DistortionModel::kFisheye;
  cam.model.distortion = {0.0, 0.0, 0.0, 0.0, 0.0};  // equidistant: radius = f theta
  cam.model.K(0, 0) = cam.model.K(1, 1) = 50;        // 90 degrees at 78.5 px from the centre
  PipelineOptions o;
  o.erode_px = 0;
  o.discontinuity_abs_m = 1.0;
  const View view = blockView(cam, 0, cam.model.width, 0, cam.model.height, 0.2);
  const LiftedView lifted = liftView(cam, view, o);
  ASSERT_EQ(lifted.points.size(), 1u);
  ASSERT_GT(lifted.points[0].cols(), 0);
  EXPECT_TRUE(lifted.points[0].allFinite());
  std::size_t beyond = 0;
  for (int v = 0; v < cam.model.height; ++v)
    for (int u = 0; u < cam.model.width; ++u)
      if (!cam.model.undistortNormalized(Eigen::Vector2d(u, v)).allFinite()) ++beyond;
  ASSERT_GT(beyond, 0u);
  EXPECT_EQ(static_cast<std::size_t>(lifted.points[0].cols()) + beyond, lifted.mask_pixels[0]);
  EXPECT_EQ(lifted.rejected_range, beyond);
  double worst = 0;
  for (Eigen::Index i = 0; i < lifted.points[0].cols(); i += 5) {
    const Eigen::Vector3d p_camera = cam.model.T_base_camera.inverse() * lifted.points[0].col(i);
    EXPECT_NEAR(p_camera.z(), 0.8, 1e-6);
    const auto px = cam.model.project(p_camera);
    ASSERT_TRUE(px);
    worst = std::max(worst, std::abs(px->x() - std::round(px->x())) + std::abs(px->y() - std::round(px->y())));
  }
  EXPECT_LT(worst, 1e-6);
}

// A ray table gives the points lifting through the model gives, to the bit, for a plumb-bob and a
// wide fisheye lens (whose corners have no ray: dropped as out of range either way); a table
// built for other intrinsics is not used.
TEST(Pipeline, RayTablesLiftExactlyAsTheCameraModelDoes) {
  for (const auto model : {calib::DistortionModel::kPlumbBob, calib::DistortionModel::kFisheye}) {
    auto cam = downCamera();
    cam.model.distortion_model = model;
    if (model == calib::DistortionModel::kPlumbBob) {
      cam.model.distortion = {-0.2, 0.05, 0.001, -0.001, 0.01};
    } else {
      cam.model.distortion = {0.01, -0.002, 0.0, 0.0, 0.0};
      cam.model.K(0, 0) = cam.model.K(1, 1) = 50;  // 90 degrees inside the image
    }
    PipelineOptions o;
    o.erode_px = 0;
    o.discontinuity_abs_m = 1.0;
    View view = blockView(cam, 0, cam.model.width, 0, cam.model.height, 0.2);
    // depths that vary, so that a table that were off by a pixel would show
    for (std::size_t i = 0; i < view.depth.depth_m.size(); ++i) view.depth.depth_m[i] += 1e-4f * static_cast<float>(i % 97);
    const auto table = makeRayTable(cam.model);
    ASSERT_TRUE(table->matches(cam.model));
    const LiftedView through_model = liftView(cam, view, o);
    const LiftedView through_table = liftView(cam, view, o, table.get());
    ASSERT_EQ(through_model.points.size(), 1u);
    ASSERT_GT(through_model.points[0].cols(), 1000);
    EXPECT_TRUE(sameMatrix(through_table.points[0], through_model.points[0])) << calib::toString(model);
    EXPECT_TRUE(sameMatrix(through_table.background, through_model.background)) << calib::toString(model);
    EXPECT_EQ(through_table.rejected_range, through_model.rejected_range);
    if (model == calib::DistortionModel::kFisheye) {
      EXPECT_GT(through_table.rejected_range, 0u);
    }
    // other intrinsics: the table does not match and is not used
    SceneCamera other = cam;
    other.model.K(0, 2) += 3.0;
    EXPECT_FALSE(table->matches(other.model));
    EXPECT_TRUE(sameMatrix(liftView(other, view, o, table.get()).points[0], liftView(other, view, o).points[0]));
  }
  // a pinhole needs none (its closed form is as fast); the bundled scenes' cameras are distorted
  const auto pinhole = oneCameraScene();
  EXPECT_EQ(makePipelineCache(pinhole).rays.front(), nullptr);
  const auto scene = readSceneDescription(std::string(TANGENT_SOURCE_DIR) + "/data/scenes/tabletop_small").value();
  const PipelineCache cache = makePipelineCache(scene);
  ASSERT_EQ(cache.rays.size(), scene.cameras.size());
  const auto views = loadViews(scene).value();
  const auto with = runScenePipeline(scene, views, PipelineOptions{}, &cache).value();
  const auto without = runScenePipeline(scene, views, PipelineOptions{}).value();
  ASSERT_EQ(with.fits.size(), without.fits.size());
  for (std::size_t i = 0; i < with.fits.size(); ++i) {
    EXPECT_EQ(with.fits[i].box.center_base, without.fits[i].box.center_base) << with.fits[i].name;
    EXPECT_EQ(with.fits[i].box.size_m, without.fits[i].box.size_m) << with.fits[i].name;
  }
}

// object_stride_px n lifts the object pixels at every n-th column and row (u and v multiples of
// n) and those in the ring at the mask's edge (object_border_px), nothing else; mask counts stay
// whole, and the depth shares (what decides points or visual hull) come out as with every pixel.
TEST(Pipeline, ObjectStrideLiftsEveryNthPixelAndKeepsTheShares) {
  const auto cam = downCamera();
  PipelineOptions o;
  o.erode_px = 0;
  o.discontinuity_abs_m = 1.0;
  const View view = blockView(cam, 61, 100, 40, 81, 0.1);  // 39 x 41 pixels from odd and even edges
  for (const int stride : {1, 2, 3}) {
    o.object_stride_px = stride;
    const LiftedView lifted = liftView(cam, view, o);
    ASSERT_EQ(lifted.points.size(), 1u);
    EXPECT_EQ(lifted.mask_pixels, std::vector<std::size_t>{39 * 41});
    // with a stride, the ring next to the mask's edge at full resolution: erode_px is 0 here, so
    // the pixels within 1 + object_border_px of the block's edge, counting its outermost as 0
    const auto ring = [&](int u, int v) {
      const int inward = std::min({u - 61, 99 - u, v - 40, 80 - v});
      return stride > 1 && inward < 1 + o.object_border_px;
    };
    int expected = 0;
    for (int v = 40; v < 81; ++v)
      for (int u = 61; u < 100; ++u) expected += (u % stride == 0 && v % stride == 0) || ring(u, v);
    ASSERT_EQ(lifted.points[0].cols(), expected) << stride;
    for (Eigen::Index i = 0; i < lifted.points[0].cols(); ++i) {
      const auto px = cam.model.project(cam.model.T_base_camera.inverse() * lifted.points[0].col(i));
      ASSERT_TRUE(px);
      const int u = static_cast<int>(std::lround(px->x())), v = static_cast<int>(std::lround(px->y()));
      EXPECT_TRUE((u % stride == 0 && v % stride == 0) || ring(u, v)) << u << " " << v;
    }
  }
  const auto scene = readSceneDescription(std::string(TANGENT_SOURCE_DIR) + "/data/scenes/tabletop_small").value();
  const auto views = loadViews(scene).value();
  PipelineOptions every, sampled;
  sampled.object_stride_px = 2;
  const auto a = runScenePipeline(scene, views, every).value();
  const auto b = runScenePipeline(scene, views, sampled).value();
  ASSERT_EQ(a.clouds.size(), b.clouds.size());
  for (std::size_t i = 0; i < a.clouds.size(); ++i) {
    ASSERT_EQ(a.clouds[i].id, b.clouds[i].id);
    EXPECT_EQ(a.clouds[i].shares.mask_pixels, b.clouds[i].shares.mask_pixels) << a.clouds[i].name;
    EXPECT_NEAR(b.clouds[i].shares.consistent(), a.clouds[i].shares.consistent(), 0.01) << a.clouds[i].name;
    // a quarter of the points, and the ring at the mask's edge
    EXPECT_GT(b.clouds[i].raw_points, a.clouds[i].raw_points / 4) << a.clouds[i].name;
    EXPECT_LT(b.clouds[i].raw_points, a.clouds[i].raw_points / 2) << a.clouds[i].name;
  }
  ASSERT_EQ(a.fits.size(), b.fits.size());
  for (std::size_t i = 0; i < a.fits.size(); ++i) EXPECT_EQ(a.fits[i].source.method, b.fits[i].source.method) << a.fits[i].name;
}

// A previous orientation (PipelineCache::orientations) is kept when the box of the points in it
// is within orientation_keep of the smallest: a vertical cylinder's box keeps any yaw it is
// given; a cuboid's does not take one 30 degrees off (its box would be far larger). Either way
// the box holds every point.
TEST(Pipeline, ABoxKeepsTheHintedOrientationWhereItFitsAsWell) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(0, 2 * M_PI), height(0.0, 0.12), unit(0, 1);
  ObjectCloud can, cuboid;
  can.id = 1, cuboid.id = 2;
  can.points_base.resize(3, 4000);
  cuboid.points_base.resize(3, 4000);
  for (Eigen::Index i = 0; i < 4000; ++i) {
    const double a = angle(rng);
    can.points_base.col(i) = Eigen::Vector3d(0.5 + 0.035 * std::cos(a), 0.1 + 0.035 * std::sin(a), height(rng));
    cuboid.points_base.col(i) = Eigen::Vector3d(0.3 + 0.1 * (unit(rng) - 0.5), -0.1 + 0.04 * (unit(rng) - 0.5), height(rng));
  }
  can.views = cuboid.views = {0, 1};
  PipelineOptions o;
  o.support_completion = false;
  const auto yawed = [](double yaw) { return Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(); };
  const auto holds = [](const OrientedBox& b, const Eigen::Matrix3Xd& p) {
    for (Eigen::Index i = 0; i < p.cols(); ++i)
      if (!b.contains(p.col(i), 1e-9)) return false;
    return true;
  };
  const BoxFit free_can = fitObjectBox(can, std::nullopt, o).value();
  for (const double yaw : {0.1, 0.4, 0.7}) {
    const Eigen::Matrix3d hint = yawed(yaw);
    const BoxFit kept = fitObjectBox(can, std::nullopt, o, false, &hint).value();
    EXPECT_TRUE(kept.box.R_base_box.isApprox(hint, 1e-12)) << yaw;
    EXPECT_LE(kept.box.volume(), (1 + o.orientation_keep) * free_can.box.volume() * 1.001) << yaw;
    EXPECT_TRUE(holds(kept.box, can.points_base)) << yaw;
  }
  const BoxFit free_cuboid = fitObjectBox(cuboid, std::nullopt, o).value();
  const Eigen::Matrix3d off = yawed(0.52) * free_cuboid.box.R_base_box;
  const BoxFit refused = fitObjectBox(cuboid, std::nullopt, o, false, &off).value();
  EXPECT_FALSE(refused.box.R_base_box.isApprox(off, 1e-6));
  EXPECT_NEAR(refused.box.volume(), free_cuboid.box.volume(), 1e-12);
  EXPECT_TRUE(holds(refused.box, cuboid.points_base));
  // and off: the smallest box, whatever the hint
  o.orientation_keep = 0;
  const Eigen::Matrix3d hint = yawed(0.4);
  EXPECT_LE(fitObjectBox(can, std::nullopt, o, false, &hint).value().box.volume(), free_can.box.volume() * (1 + 1e-9));
}

TEST(Pipeline, ErosionRejectsPixelsNearMaskEdges) {
  const auto cam = downCamera();
  PipelineOptions o;
  o.discontinuity_abs_m = 1.0;
  const View view = blockView(cam, 60, 100, 40, 80, 0.1);
  o.erode_px = 3;
  const LiftedView lifted = liftView(cam, view, o);
  ASSERT_EQ(lifted.points.size(), 1u);
  // pixels within 3 of the boundary go: (40 - 2*3) squared remain, give or take the one-sided edge
  EXPECT_LE(lifted.points[0].cols(), 35 * 35);
  EXPECT_GE(lifted.points[0].cols(), 33 * 33);
  EXPECT_EQ(static_cast<std::size_t>(lifted.points[0].cols()) + lifted.rejected_edge, 40u * 40u);
}

TEST(Pipeline, FlyingPixelsAndOutOfRangeDepthsAreRejected) {
  const auto cam = downCamera();
  PipelineOptions o;
  o.erode_px = 0;
  View view = blockView(cam, 60, 100, 40, 80, 0.1);
  // a mixed pixel inside the block: halfway between block top and table
  view.depth.depth_m[static_cast<std::size_t>(60 * cam.model.width + 80)] = 0.95f;
  // a depth beyond the range
  view.depth.depth_m[static_cast<std::size_t>(50 * cam.model.width + 70)] = 9.0f;
  const LiftedView lifted = liftView(cam, view, o);
  EXPECT_GE(lifted.rejected_flying, 1u);
  EXPECT_EQ(lifted.rejected_range, 1u);
  for (Eigen::Index i = 0; i < lifted.points[0].cols(); ++i) EXPECT_NEAR(lifted.points[0](2, i), 0.1, 1e-6);
}

// Random ids in blobs of 5 x 4 pixels, so runs are short and ids interleave along a row; depths
// in [0.5, 0.9] m with 15% holes, rounded to `step_m` when it is > 0 (sensor quantisation: many
// equal values in a window).
View blobView(const SceneCamera& cam, unsigned seed, float step_m) {
  const int w = cam.model.width, h = cam.model.height;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> depth(0.5f, 0.9f);
  std::uniform_int_distribution<int> id_of(0, 3);
  std::bernoulli_distribution hole(0.15);
  View view;
  view.depth.width = view.mask.width = w;
  view.depth.height = view.mask.height = h;
  view.depth.depth_m.resize(static_cast<std::size_t>(w * h));
  view.mask.ids.resize(static_cast<std::size_t>(w * h));
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const auto i = static_cast<std::size_t>(y * w + x);
      std::mt19937 blob(static_cast<unsigned>((y / 4) * 1000 + x / 5) + seed);
      view.mask.ids[i] = static_cast<std::uint32_t>(id_of(blob));
      const float z = depth(rng);
      view.depth.depth_m[i] = hole(rng) ? 0.0f : step_m > 0 ? std::round(z / step_m) * step_m : z;
    }
  return view;
}

// The in-mask median is computed incrementally (a window slid along each row); it must give the
// value a fresh gather-and-select gives at every pixel: ragged masks, holes, image borders, ids
// that interleave along a row, and quantised depths (runs of equal values).
TEST(Pipeline, InMaskMedianMatchesABruteForceMedian) {
  const auto cam = downCamera();
  const int w = cam.model.width, h = cam.model.height;
  for (const float step_m : {0.0f, 0.001f, 0.05f}) {
    for (const int r : {1, 2, 3}) {
      const View view = blobView(cam, 13, step_m);
      PipelineOptions o;
      o.erode_px = 0;
      o.discontinuity_abs_m = 10.0;  // keep every pixel: this test is about the median alone
      o.depth_median_px = r;
      const LiftedView lifted = liftView(cam, view, o);
      std::vector<Eigen::Index> next(lifted.ids.size(), 0);
      std::size_t checked = 0;
      for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
          const auto i = static_cast<std::size_t>(y * w + x);
          const std::uint32_t id = view.mask.ids[i];
          if (id == 0 || !(view.depth.depth_m[i] > 0)) continue;
          std::vector<float> values;
          for (int yy = std::max(0, y - r); yy <= std::min(h - 1, y + r); ++yy)
            for (int xx = std::max(0, x - r); xx <= std::min(w - 1, x + r); ++xx) {
              const auto j = static_cast<std::size_t>(yy * w + xx);
              if (view.mask.ids[j] == id && view.depth.depth_m[j] > 0) values.push_back(view.depth.depth_m[j]);
            }
          std::sort(values.begin(), values.end());
          const float expected =
              2 * values.size() < static_cast<std::size_t>((2 * r + 1) * (2 * r + 1)) ? view.depth.depth_m[i]
                                                                                       : values[values.size() / 2];
          const auto k = static_cast<std::size_t>(std::find(lifted.ids.begin(), lifted.ids.end(), id) - lifted.ids.begin());
          ASSERT_LT(k, lifted.ids.size());
          ASSERT_LT(next[k], lifted.points[k].cols());
          const Eigen::Vector3d p_camera = cam.model.T_base_camera.inverse() * lifted.points[k].col(next[k]++);
          ASSERT_NEAR(p_camera.z(), expected, 1e-6) << "r " << r << " step " << step_m << " pixel " << x << ", " << y;
          ++checked;
        }
      EXPECT_GT(checked, static_cast<std::size_t>(w * h / 2));
    }
  }
}

// The edge band is built from whole-image comparisons; it must reject exactly the pixels of its
// definition, evaluated here pixel by pixel: a pixel whose id differs from its right or lower
// neighbour marks itself and that neighbour, and erode_px = e rejects every pixel within e - 1
// (Chebyshev) of a mark. Background samples are subject to the same band.
TEST(Pipeline, EdgeBandMatchesItsDefinition) {
  const auto cam = downCamera();
  const int w = cam.model.width, h = cam.model.height;
  View view = blobView(cam, 29, 0.0f);
  std::fill(view.depth.depth_m.begin(), view.depth.depth_m.end(), 0.7f);  // every pixel valid, none flying
  std::vector<char> marked(static_cast<std::size_t>(w * h), 0);
  const auto id = [&](int x, int y) { return view.mask.ids[static_cast<std::size_t>(y * w + x)]; };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const bool right = x + 1 < w && id(x + 1, y) != id(x, y), down = y + 1 < h && id(x, y + 1) != id(x, y);
      if (!right && !down) continue;
      marked[static_cast<std::size_t>(y * w + x)] = 1;
      if (x + 1 < w) marked[static_cast<std::size_t>(y * w + x + 1)] = 1;
      if (y + 1 < h) marked[static_cast<std::size_t>((y + 1) * w + x)] = 1;
    }
  for (const int erode : {1, 2, 3}) {
    PipelineOptions o;
    o.erode_px = erode;
    o.depth_median_px = 0;
    const LiftedView lifted = liftView(cam, view, o);
    std::vector<std::vector<Eigen::Vector2i>> expected(lifted.ids.size());
    std::size_t rejected = 0, background = 0;
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        bool in_band = false;
        for (int yy = std::max(0, y - erode + 1); yy <= std::min(h - 1, y + erode - 1); ++yy)
          for (int xx = std::max(0, x - erode + 1); xx <= std::min(w - 1, x + erode - 1); ++xx)
            in_band |= marked[static_cast<std::size_t>(yy * w + xx)] != 0;
        if (id(x, y) == 0) {
          background += !in_band && x % o.background_stride_px == 0 && y % o.background_stride_px == 0;
          continue;
        }
        const auto k = static_cast<std::size_t>(std::find(lifted.ids.begin(), lifted.ids.end(), id(x, y)) - lifted.ids.begin());
        ASSERT_LT(k, lifted.ids.size());
        if (in_band) {
          ++rejected;
        } else {
          expected[k].emplace_back(x, y);
        }
      }
    EXPECT_EQ(lifted.rejected_edge, rejected) << "erode " << erode;
    EXPECT_EQ(static_cast<std::size_t>(lifted.background.cols()), background) << "erode " << erode;
    for (std::size_t k = 0; k < lifted.ids.size(); ++k) {
      ASSERT_EQ(static_cast<std::size_t>(lifted.points[k].cols()), expected[k].size()) << "erode " << erode;
      for (std::size_t j = 0; j < expected[k].size(); ++j) {
        const Eigen::Vector3d p_camera = cam.model.T_base_camera.inverse() * lifted.points[k].col(static_cast<Eigen::Index>(j));
        const auto px = cam.model.project(p_camera);
        ASSERT_TRUE(px);
        ASSERT_NEAR(px->x(), expected[k][j].x(), 1e-6) << "erode " << erode << " id " << lifted.ids[k];
        ASSERT_NEAR(px->y(), expected[k][j].y(), 1e-6) << "erode " << erode << " id " << lifted.ids[k];
      }
    }
  }
}

TEST(Pipeline, FusesTheSameIdAcrossViews) {
  SceneDescription scene = oneCameraScene();
  scene.cameras.push_back(downCamera());
  scene.cameras[1].model.name = "second";
  scene.objects.push_back({1, "block", ObjectRole::kObstacle, 0.01});
  LiftedView a, b;
  a.camera_index = 0;
  b.camera_index = 1;
  a.ids = {1};
  std::mt19937 rng(5);
  a.points = {tangent::testing::uniformMatrix(rng, 3, 10)};
  b.ids = {1, 2};
  b.points = {tangent::testing::uniformMatrix(rng, 3, 5), tangent::testing::uniformMatrix(rng, 3, 3)};
  const auto clouds = fuseObjects(scene, {a, b});
  ASSERT_EQ(clouds.size(), 2u);
  EXPECT_EQ(clouds[0].name, "block");
  EXPECT_EQ(clouds[0].points_base.cols(), 15);
  EXPECT_EQ(clouds[0].views, (std::vector<std::size_t>{0, 1}));
  EXPECT_DOUBLE_EQ(clouds[0].margin_m, 0.01);
  EXPECT_EQ(clouds[1].name, "obj_2");
  EXPECT_EQ(clouds[1].views, std::vector<std::size_t>{1});
  EXPECT_TRUE(clouds[0].points_base.leftCols(10).isApprox(a.points[0]));
}

TEST(Pipeline, CleaningRemovesStrayPointsAndKeepsTheObject) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  ObjectCloud c;
  c.id = 3;
  const int n = 4000;
  c.points_base.resize(3, n + 5);
  for (int i = 0; i < n; ++i) c.points_base.col(i) = Eigen::Vector3d(u(rng), u(rng), u(rng) + 0.5);
  for (int i = 0; i < 5; ++i) c.points_base.col(n + i) = Eigen::Vector3d(0.4 + 0.05 * i, 0.3, 0.9);  // far strays
  c.raw_points = n + 5;
  PipelineOptions o;
  cleanCloud(&c, o);
  EXPECT_LT(c.fit_points.cols(), c.points_base.cols());  // voxel centroids, fewer than the points
  EXPECT_GE(c.points_base.cols(), n * 97 / 100);
  EXPECT_LT(c.points_base.row(0).maxCoeff(), 0.051);  // every stray point is gone
  EXPECT_LT(c.fit_points.row(0).maxCoeff(), 0.051);
}

// The voxel grid hashes points into a table that grows as voxels appear; its centroids must be
// those of a plain ordered map of voxels (sums in point order, voxels in key order), on a cloud
// of many voxels with several points each and runs of points in one voxel.
TEST(Pipeline, VoxelGridMatchesAnOrderedMapOfVoxels) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  ObjectCloud c;
  const int n = 30000;
  c.points_base.resize(3, n);
  for (int i = 0; i < n; ++i)
    c.points_base.col(i) = i % 4 == 0 || i == 0 ? Eigen::Vector3d(u(rng), u(rng), u(rng))
                                                : Eigen::Vector3d(c.points_base.col(i - 1) + Eigen::Vector3d::Constant(0.0005));
  const Eigen::Matrix3Xd raw = c.points_base;
  PipelineOptions o;
  o.outlier_neighbours = 0;  // every voxel kept: this test is about the grid alone
  cleanCloud(&c, o);
  std::map<std::array<std::int64_t, 3>, std::pair<Eigen::Vector3d, int>> voxels;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d f = (raw.col(i) / o.voxel_m).array().floor();
    auto& [sum, count] = voxels[{static_cast<std::int64_t>(f.x()), static_cast<std::int64_t>(f.y()),
                                 static_cast<std::int64_t>(f.z())}];
    if (count == 0) sum.setZero();
    sum += raw.col(i);
    ++count;
  }
  ASSERT_EQ(static_cast<std::size_t>(c.fit_points.cols()), voxels.size());
  ASSERT_GT(voxels.size(), 5000u);
  Eigen::Index j = 0;
  for (const auto& [key, voxel] : voxels) EXPECT_EQ(c.fit_points.col(j++), voxel.first / voxel.second) << j;
  EXPECT_TRUE(sameMatrix(c.points_base, raw));
}

// The outlier removal finds neighbours on a grid; it must keep exactly the points a brute-force
// evaluation of the same definition keeps (PCL's: mean distance to the k nearest, itself
// excluded, above mean + 2.5 sample stddev is out), on an uneven cloud with clusters and strays.
TEST(Pipeline, OutlierRemovalMatchesABruteForceEvaluation) {
  std::mt19937 rng(17);
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  ObjectCloud c;
  const int n = 1500;
  c.points_base.resize(3, n);
  for (int i = 0; i < n; ++i) {
    const double spread = i % 3 == 0 ? 0.002 : 0.02;  // a dense blob inside a sparse one
    c.points_base.col(i) = i % 50 == 0 ? Eigen::Vector3d(u(rng), u(rng), u(rng))
                                       : Eigen::Vector3d(g(rng), g(rng), g(rng)) * spread;
  }
  const Eigen::Matrix3Xd raw = c.points_base;
  PipelineOptions o;
  o.voxel_m = 0;  // every point is scored, not voxel centroids
  cleanCloud(&c, o);
  const int k = o.outlier_neighbours;
  std::vector<float> scores(n);
  double sum = 0, sq = 0;
  for (int i = 0; i < n; ++i) {
    std::vector<double> d(n);
    for (int j = 0; j < n; ++j) d[static_cast<std::size_t>(j)] = (raw.col(j) - raw.col(i)).norm();
    std::sort(d.begin(), d.end());
    double s = 0;
    for (int j = 1; j <= k; ++j) s += d[static_cast<std::size_t>(j)];
    scores[static_cast<std::size_t>(i)] = static_cast<float>(s / k);
    sum += scores[static_cast<std::size_t>(i)];
    sq += scores[static_cast<std::size_t>(i)] * scores[static_cast<std::size_t>(i)];
  }
  const double threshold = sum / n + o.outlier_stddev * std::sqrt((sq - sum * sum / n) / (n - 1));
  std::vector<Eigen::Index> kept;
  for (int i = 0; i < n; ++i)
    if (scores[static_cast<std::size_t>(i)] <= threshold) kept.push_back(i);
  ASSERT_LT(kept.size(), static_cast<std::size_t>(n));  // some points are outliers
  ASSERT_EQ(c.points_base.cols(), static_cast<Eigen::Index>(kept.size()));
  for (std::size_t j = 0; j < kept.size(); ++j)
    EXPECT_EQ(c.points_base.col(static_cast<Eigen::Index>(j)), raw.col(kept[j])) << j;
}

TEST(Pipeline, DetectsTheTablePlaneWithItsNormalTowardsTheCameras) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  std::normal_distribution<double> noise(0.0, 0.002);
  // a table tilted by 5 degrees, plus clutter above it
  const Eigen::Vector3d n = Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitX()) * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  Eigen::Matrix3Xd pts(3, 3000);
  for (int i = 0; i < 2400; ++i) pts.col(i) = 0.7 * n + u(rng) * e1 + u(rng) * e2 + noise(rng) * n;
  for (int i = 2400; i < 3000; ++i) pts.col(i) = Eigen::Vector3d(u(rng), u(rng), 0.8 + std::abs(u(rng)));
  PipelineOptions o;
  std::size_t inliers = 0;
  // cameras below: the normal must point down
  auto plane = detectPlane(pts, Eigen::Vector3d(0, 0, -1), o, &inliers);
  ASSERT_TRUE(plane) << plane.message();
  EXPECT_GT(plane->normal.dot(-n), 0.9999);
  EXPECT_NEAR(plane->offset_m, -0.7, 0.002);
  EXPECT_GE(inliers, 2300u);
  auto up = detectPlane(pts, Eigen::Vector3d(0, 0, 3), o);
  ASSERT_TRUE(up);
  EXPECT_GT(up->normal.dot(n), 0.9999);
  EXPECT_FALSE(detectPlane(pts.leftCols(50), Eigen::Vector3d(0, 0, 3), o));
}

ObjectCloud cubeTopAndSides(double bottom_m, double side_m, int per_face, std::mt19937* rng) {
  // the visible faces of a cube (top and four sides), never its bottom
  std::uniform_real_distribution<double> u(-side_m / 2, side_m / 2);
  std::uniform_real_distribution<double> h(bottom_m, bottom_m + side_m);
  ObjectCloud c;
  c.id = 5;
  c.name = "cube";
  c.views = {0};
  c.points_base.resize(3, 5 * per_face);
  int k = 0;
  for (int i = 0; i < per_face; ++i) c.points_base.col(k++) = Eigen::Vector3d(u(*rng), u(*rng), bottom_m + side_m);
  for (int s = 0; s < 4; ++s)
    for (int i = 0; i < per_face; ++i) {
      const double a = u(*rng), z = h(*rng), e = (s % 2 ? 1 : -1) * side_m / 2;
      c.points_base.col(k++) = s < 2 ? Eigen::Vector3d(e, a, z) : Eigen::Vector3d(a, e, z);
    }
  c.fit_points = c.points_base;
  return c;
}

TEST(Pipeline, SupportCompletionExtendsBoxesOfObjectsStandingOnTheTable) {
  std::mt19937 rng(3);
  constraints::Plane table;
  table.normal = Eigen::Vector3d::UnitZ();
  table.offset_m = 0.0;
  PipelineOptions o;
  // seen from 1 cm above the table up: the box must reach down to the table
  auto cube = cubeTopAndSides(0.01, 0.1, 300, &rng);
  auto fit = fitObjectBox(cube, table, o);
  ASSERT_TRUE(fit) << fit.message();
  EXPECT_TRUE(fit->completed);
  EXPECT_NEAR(fit->gap_to_table_m, 0.01, 1e-3);
  const auto& b = fit->box;
  const double bottom = b.center_base.z() - (b.R_base_box.transpose().col(2).cwiseAbs().dot(b.size_m)) / 2;
  EXPECT_NEAR(bottom, -o.support_depth_m, 1e-6);  // a little into the table (the plane's uncertainty)
  // hovering 10 cm up: not completed, the box keeps the seen extent
  auto high = cubeTopAndSides(0.10, 0.1, 300, &rng);
  auto fit_high = fitObjectBox(high, table, o);
  ASSERT_TRUE(fit_high);
  EXPECT_FALSE(fit_high->completed);
  o.support_completion = false;
  auto fit_off = fitObjectBox(cube, table, o);
  ASSERT_TRUE(fit_off);
  EXPECT_FALSE(fit_off->completed);
  EXPECT_LT(fit_off->box.volume(), fit->box.volume());
}

TEST(Pipeline, BoxesHoldEveryInlierPointAndTheMargin) {
  std::mt19937 rng(5);
  auto cube = cubeTopAndSides(0.2, 0.08, 400, &rng);
  PipelineOptions o;
  cleanCloud(&cube, o);  // fit_points become voxel centroids, strictly inside the raw extent
  cube.margin_m = 0.0;
  auto fit = fitObjectBox(cube, std::nullopt, o);
  ASSERT_TRUE(fit);
  for (Eigen::Index i = 0; i < cube.points_base.cols(); ++i)
    EXPECT_TRUE(fit->box.contains(cube.points_base.col(i), 1e-9)) << i;
  cube.margin_m = 0.01;
  auto inflated = fitObjectBox(cube, std::nullopt, o);
  ASSERT_TRUE(inflated);
  EXPECT_TRUE((inflated->box.size_m - fit->box.size_m).isApprox(Eigen::Vector3d::Constant(0.02), 1e-9));
}

TEST(Pipeline, RunsEndToEndAndSkipsTargetsAndSparseObjects) {
  SceneDescription scene = oneCameraScene();
  scene.objects.push_back({1, "block", ObjectRole::kObstacle, 0.0});
  scene.objects.push_back({2, "apple", ObjectRole::kTarget, 0.0});
  scene.objects.push_back({4, "ghost", ObjectRole::kObstacle, 0.0});
  const auto& cam = scene.cameras[0];
  View view = blockView(cam, 20, 70, 20, 70, 0.1);
  // the target: a second block; and id 3, a speck of 4 pixels
  for (int y = 30; y < 60; ++y)
    for (int x = 100; x < 130; ++x) {
      view.depth.depth_m[static_cast<std::size_t>(y * cam.model.width + x)] = 0.95f;
      view.mask.ids[static_cast<std::size_t>(y * cam.model.width + x)] = 2;
    }
  for (int y = 100; y < 102; ++y)
    for (int x = 140; x < 142; ++x) view.mask.ids[static_cast<std::size_t>(y * cam.model.width + x)] = 3;
  view.frame = "000000";
  PipelineOptions o;
  o.erode_px = 1;
  auto r = runScenePipeline(scene, {view}, o);
  ASSERT_TRUE(r) << r.message();
  ASSERT_TRUE(r->table);
  EXPECT_NEAR(r->table->offset_m, 0.0, 1e-3);
  EXPECT_GT(r->table->normal.z(), 0.999);  // towards the camera above
  ASSERT_EQ(r->constraints.boxes.size(), 1u);
  const auto& box = r->constraints.boxes[0];
  EXPECT_EQ(box.name, "block");
  EXPECT_EQ(box.views, 1);
  // only the block's top (z = 0.1) is seen and nothing below it: completion takes the box down to
  // the table
  const double height = box.R_base_box.transpose().col(2).cwiseAbs().dot(box.size_m);
  EXPECT_NEAR(height, 0.1 + o.support_depth_m, 1e-3);  // and a little into the table
  EXPECT_NEAR(box.center_m.z(), 0.05 - o.support_depth_m / 2, 1e-3);
  ASSERT_EQ(r->constraints.planes.size(), 1u);
  // warnings: the 4-pixel speck (id 3) and the declared but unseen ghost
  bool speck = false, ghost = false, undeclared = false;
  for (const auto& w : r->warnings) {
    speck |= w.find("obj_3") != std::string::npos && w.find("points") != std::string::npos;
    ghost |= w.find("ghost") != std::string::npos;
    undeclared |= w.find("mask id 3 is not declared") != std::string::npos;
  }
  EXPECT_TRUE(speck);
  EXPECT_TRUE(ghost);
  EXPECT_TRUE(undeclared);
  EXPECT_FALSE(runScenePipeline(scene, {}, o));
}

// Views, objects and boxes are shared out over threads; every thread count must give the very
// same result as one thread (the bundled small scene: two views, distortion, several objects).
// Live mode's regions (PipelineCache::regions: where a tracked object can be now) bound the boxes
// of objects without good depth: a dark block seen by one camera gets the part of its viewing
// cone inside its region instead of the whole cone to the table, and a mask too small for a box
// of its own (a sliver the arm left visible) still gives one inside its region, where without a
// region it is skipped.
TEST(Pipeline, RegionsBoundTheHullsOfTrackedObjects) {
  SceneDescription scene = oneCameraScene();
  scene.objects.push_back({1, "dark", ObjectRole::kObstacle, 0.0});
  scene.objects.push_back({3, "sliver", ObjectRole::kObstacle, 0.0});
  const auto& cam = scene.cameras[0];
  View view = blockView(cam, 20, 70, 20, 70, 0.1);
  for (std::size_t i = 0; i < view.mask.ids.size(); ++i)
    if (view.mask.ids[i] == 1) view.depth.depth_m[i] = 0.0f;  // no return: dark
  for (int y = 100; y < 102; ++y)
    for (int x = 140; x < 142; ++x) view.mask.ids[static_cast<std::size_t>(y * cam.model.width + x)] = 3;
  view.frame = "000000";
  PipelineOptions o;
  o.erode_px = 1;
  o.table = constraints::Plane{};  // z = 0: the lone dark block would otherwise hide most of the plane's evidence
  o.table->name = "table";
  o.table->normal = Eigen::Vector3d::UnitZ();
  o.detect_plane = false;
  const auto boxOf = [](const SceneResult& r, const std::string& name) -> const constraints::Box* {
    for (const auto& b : r.constraints.boxes)
      if (b.name == name) return &b;
    return nullptr;
  };
  auto free = runScenePipeline(scene, {view}, o);
  ASSERT_TRUE(free) << free.message();
  const constraints::Box* cone = boxOf(*free, "dark");
  ASSERT_NE(cone, nullptr);
  EXPECT_EQ(boxOf(*free, "sliver"), nullptr);  // 4 pixels: skipped
  // the block: pixels [20, 70) at f = 150 from 1 m, its top 0.1 m above the table
  const auto pixelAt = [&](double u, double v, double z) {
    return Eigen::Vector3d((u - cam.model.cx()) / 150 * (1 - z), -(v - cam.model.cy()) / 150 * (1 - z), z);
  };
  PipelineCache cache;
  OrientedBox dark_region, sliver_region;
  // the block's cone from 2 cm below its top to the table, and 2 cm on every side
  dark_region.center_base = pixelAt(44.5, 44.5, 0.06);
  dark_region.size_m = (pixelAt(69.5, 19.5, 0.0) - pixelAt(19.5, 69.5, 0.0)).cwiseAbs() + Eigen::Vector3d(0.04, 0.04, 0);
  dark_region.size_m.z() = 0.16;
  sliver_region.center_base = pixelAt(141, 101, 0.05);
  sliver_region.size_m = Eigen::Vector3d(0.05, 0.05, 0.1);
  cache.regions = {{1, dark_region}, {3, sliver_region}};
  auto bounded = runScenePipeline(scene, {view}, o, &cache);
  ASSERT_TRUE(bounded) << bounded.message();
  const constraints::Box* dark = boxOf(*bounded, "dark");
  const constraints::Box* sliver = boxOf(*bounded, "sliver");
  ASSERT_NE(dark, nullptr);
  ASSERT_NE(sliver, nullptr);
  const auto volume = [](const constraints::Box& b) { return b.size_m.prod(); };
  EXPECT_LT(volume(*dark), 0.5 * volume(*cone)) << dark->size_m.transpose() << " against " << cone->size_m.transpose();
  EXPECT_LE(volume(*sliver), sliver_region.volume() * 1.001);
  // both inside their regions (their centres), and the dark box still holds the block's corners
  EXPECT_TRUE(sliver_region.contains(sliver->center_m));
  OrientedBox as_box;
  as_box.center_base = dark->center_m;
  as_box.R_base_box = dark->R_base_box;
  as_box.size_m = dark->size_m;
  for (const Eigen::Vector3d& corner : {pixelAt(20, 20, 0.1), pixelAt(69, 69, 0.1), pixelAt(20, 69, 0.0), pixelAt(69, 20, 0.0)})
    EXPECT_TRUE(as_box.contains(corner, 2e-3)) << corner.transpose();
}

TEST(Pipeline, EveryThreadCountGivesTheSameResult) {
  const auto scene = readSceneDescription(std::string(TANGENT_SOURCE_DIR) + "/data/scenes/tabletop_small");
  ASSERT_TRUE(scene) << scene.message();
  const auto views = loadViews(*scene);
  ASSERT_TRUE(views) << views.message();
  PipelineOptions o;
  o.threads = 1;
  const auto one = runScenePipeline(*scene, *views, o);
  ASSERT_TRUE(one) << one.message();
  ASSERT_GE(one->fits.size(), 2u);
  for (const int threads : {2, 3, 8, 0}) {
    o.threads = threads;
    const auto many = runScenePipeline(*scene, *views, o);
    ASSERT_TRUE(many) << many.message();
    EXPECT_EQ(many->warnings, one->warnings) << threads;
    ASSERT_EQ(many->clouds.size(), one->clouds.size()) << threads;
    for (std::size_t i = 0; i < one->clouds.size(); ++i) {
      EXPECT_TRUE(sameMatrix(many->clouds[i].points_base, one->clouds[i].points_base)) << threads;
      EXPECT_TRUE(sameMatrix(many->clouds[i].fit_points, one->clouds[i].fit_points)) << threads;
    }
    ASSERT_EQ(many->fits.size(), one->fits.size()) << threads;
    for (std::size_t i = 0; i < one->fits.size(); ++i) {
      EXPECT_EQ(many->fits[i].id, one->fits[i].id) << threads;
      EXPECT_EQ(many->fits[i].box.center_base, one->fits[i].box.center_base) << threads;
      EXPECT_EQ(many->fits[i].box.R_base_box, one->fits[i].box.R_base_box) << threads;
      EXPECT_EQ(many->fits[i].box.size_m, one->fits[i].box.size_m) << threads;
    }
    ASSERT_TRUE(many->table);
    EXPECT_EQ(many->table->normal, one->table->normal) << threads;
    EXPECT_EQ(many->table->offset_m, one->table->offset_m) << threads;
  }
}

// A block held 20 cm above the table, seen by a camera from the side: the camera sees the table
// behind the gap, so the box is not completed; from straight above nothing below the block is
// visible, so it is.
TEST(Pipeline, FreeSpaceSeenBelowAnObjectPreventsCompletion) {
  SceneDescription scene = oneCameraScene();
  // a side camera at table height + 10 cm, 1 m away along -x, looking along +x
  SceneCamera side = downCamera(200, 150);
  side.model.name = "side";
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);  // camera x = base -y
  R.col(1) = Eigen::Vector3d(0, 0, -1);  // camera y (down) = base -z
  R.col(2) = Eigen::Vector3d(1, 0, 0);   // forward = base +x
  side.model.T_base_camera.linear() = R;
  side.model.T_base_camera.translation() = Eigen::Vector3d(-1.0, 0, 0.1);
  scene.cameras = {side};
  // the side camera sees a wall 1 m behind the block (x = 1) everywhere, and the block
  View view;
  view.camera_index = 0;
  view.depth.width = view.mask.width = 200;
  view.depth.height = view.mask.height = 150;
  view.depth.depth_m.assign(200 * 150, 2.0f);
  view.mask.ids.assign(200 * 150, 0);
  ObjectCloud cloud;
  cloud.id = 1;
  cloud.name = "held";
  // the block: x in [-0.05, 0.05], y in [-0.05, 0.05], z in [0.2, 0.3]; its front face at x = -0.05
  std::vector<Eigen::Vector3d> pts;
  for (double y = -0.05; y <= 0.05; y += 0.005)
    for (double z = 0.2; z <= 0.3; z += 0.005) pts.emplace_back(-0.05, y, z);
  cloud.points_base.resize(3, static_cast<Eigen::Index>(pts.size()));
  for (std::size_t i = 0; i < pts.size(); ++i) {
    cloud.points_base.col(static_cast<Eigen::Index>(i)) = pts[i];
    const auto px = side.model.project(side.model.T_base_camera.inverse() * pts[i]);
    ASSERT_TRUE(px);
    const int u = static_cast<int>(std::lround(px->x())), v = static_cast<int>(std::lround(px->y()));
    view.depth.depth_m[static_cast<std::size_t>(v * 200 + u)] = 0.95f;
    view.mask.ids[static_cast<std::size_t>(v * 200 + u)] = 1;
  }
  cloud.fit_points = cloud.points_base;
  constraints::Plane table;
  EXPECT_GT(freeSpaceBelow(cloud, table, scene, {view}), 0.9);
  // the same block, but the camera's view of the gap is blocked by the object itself (mask id 1,
  // nearer than the samples): nothing is seen free
  View blocked = view;
  for (auto& id : blocked.mask.ids) id = 1;
  for (auto& z : blocked.depth.depth_m) z = 0.9f;
  EXPECT_EQ(freeSpaceBelow(cloud, table, scene, {blocked}), 0.0);

  PipelineOptions o;
  auto hovering = fitObjectBox(cloud, table, o, /*support_occluded=*/false);
  ASSERT_TRUE(hovering);
  EXPECT_FALSE(hovering->completed);
  auto occluded = fitObjectBox(cloud, table, o, /*support_occluded=*/true);
  ASSERT_TRUE(occluded);
  EXPECT_TRUE(occluded->completed);
  EXPECT_TRUE(occluded->support_occluded);
}

}  // namespace
}  // namespace tangent::perception
