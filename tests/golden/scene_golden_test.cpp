// The bundled scenes end to end: the constraint sets match the golden files within tolerances,
// and the boxes match the renderer's ground truth (accuracy) on tabletop_3cam.
//   regenerate the golden files: TANGENT_UPDATE_GOLDEN=1 build/tests/scene_golden_tests
#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <tuple>

#include "tangent/constraints/constraint_set.hpp"
#include "tangent/perception/pipeline.hpp"
#include "tangent/render/geometry.hpp"
#include "tangent/render/render.hpp"

namespace tangent {
namespace {

const std::string kScenes = std::string(TANGENT_SOURCE_DIR) + "/data/scenes/";
const std::string kGolden = std::string(TANGENT_TEST_DATA_DIR) + "/golden/scenes/";

perception::SceneResult runBundled(const std::string& name) {
  auto scene = perception::readSceneDescription(kScenes + name);
  EXPECT_TRUE(scene) << scene.message();
  if (!scene) return {};
  auto views = perception::loadViews(*scene);
  EXPECT_TRUE(views) << views.message();
  if (!views) return {};
  perception::PipelineOptions options;  // the CLI's defaults
  options.source_scene = "data/scenes/" + name;
  auto result = perception::runScenePipeline(*scene, *views, options);
  EXPECT_TRUE(result) << result.message();
  return result ? *result : perception::SceneResult{};
}

render::TrueBox toTrue(const constraints::Box& b, double shrink_m = 0.0) {
  render::TrueBox t;
  t.center_m = b.center_m;
  t.R_base_box = b.R_base_box;
  t.size_m = (b.size_m.array() - 2 * shrink_m).matrix();
  return t;
}

class SceneGolden : public ::testing::TestWithParam<std::string> {};

TEST_P(SceneGolden, ConstraintSetMatchesTheGoldenFile) {
  const std::string name = GetParam();
  const auto result = runBundled(name);
  const std::string golden_path = kGolden + name + ".yaml";
  if (std::getenv("TANGENT_UPDATE_GOLDEN")) {
    ASSERT_TRUE(constraints::saveConstraintSet(result.constraints, golden_path).empty());
    std::printf("rewrote %s\n", golden_path.c_str());
    return;
  }
  auto golden = constraints::readConstraintSet(golden_path);
  ASSERT_TRUE(golden) << golden.message();
  const auto& got = result.constraints;
  ASSERT_EQ(got.boxes.size(), golden->boxes.size());
  for (std::size_t i = 0; i < got.boxes.size(); ++i) {
    const auto& a = got.boxes[i];
    const auto& b = golden->boxes[i];
    SCOPED_TRACE(a.name);
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.id, b.id);
    EXPECT_EQ(a.views, b.views);
    EXPECT_NEAR(static_cast<double>(a.points), static_cast<double>(b.points), 0.02 * static_cast<double>(b.points));
    // boxes are compared as volumes (a symmetric object may turn its box about its axis)
    EXPECT_GE(render::boxIoU(toTrue(a), toTrue(b)), 0.95);
    EXPECT_NEAR(a.size_m.prod(), b.size_m.prod(), 0.03 * b.size_m.prod());
  }
  ASSERT_EQ(got.planes.size(), golden->planes.size());
  for (std::size_t i = 0; i < got.planes.size(); ++i) {
    EXPECT_GT(got.planes[i].normal.dot(golden->planes[i].normal), std::cos(0.5 * M_PI / 180));
    EXPECT_NEAR(got.planes[i].offset_m, golden->planes[i].offset_m, 0.002);
  }
  EXPECT_EQ(got.margin_m, golden->margin_m);
}

INSTANTIATE_TEST_SUITE_P(Bundled, SceneGolden, ::testing::Values("tabletop_3cam", "tabletop_small", "tabletop_glass_4cam"));

// Against the renderer's ground truth, for objects that every camera sees well (>= 1000 visible
// pixels in each of the three views):
//  * IoU between the box (object margin removed) and the true surface's tight box in the box's own
//    orientation at least that of the tight box grown by 3 mm on every side (the surface tolerance
//    below): prod s_i / (s_i + 6 mm) over the tight box's edges s_i. The bound follows from the
//    tolerance, not from the measured values, so it is per object: 0.78 for the 3 cm thick book,
//    0.87 for the cereal box; a fixed 0.85 sat on the book's measured 0.852. Comparing with one fixed "true box" would punish symmetric objects
//    (a can's box may turn freely about its axis) and near-ties (a mug's handle); so, separately,
//    that orientation must be near-optimal: its tight true box within 10% of the true
//    minimum box's volume.
//  * the box holds >= 99% of the true surface (the hidden bottom and back included) within 3 mm,
//    the depth noise at 1 m (sigma = 0.8 mm + 2.5 mm/m^2 z^2) and below the calibration error.
//  * every box holds all the inlier points it was fitted to, exactly.
TEST(SceneAccuracy, Tabletop3camBoxesMatchTheGroundTruth) {
  const auto result = runBundled("tabletop_3cam");
  auto truth = render::readGroundTruth(kScenes + "tabletop_3cam/ground_truth.yaml");
  ASSERT_TRUE(truth) << truth.message();
  auto scene = perception::readSceneDescription(kScenes + "tabletop_3cam");
  ASSERT_TRUE(scene);
  int checked = 0;
  std::printf("%-12s %8s %8s %12s %10s %10s\n", "object", "IoU", "bound", "orientation", "surface", "views");
  for (const auto& fit : result.fits) {
    const auto* object = truth->findObject(fit.id);
    ASSERT_NE(object, nullptr) << fit.name;
    for (const auto& cloud : result.clouds) {
      if (cloud.id != fit.id) continue;
      for (Eigen::Index i = 0; i < cloud.points_base.cols(); ++i)
        ASSERT_TRUE(fit.box.contains(cloud.points_base.col(i), 1e-9)) << fit.name << " point " << i;
    }
    bool fully_seen = truth->cameras.size() == 3;
    for (const auto& cam : truth->cameras) {
      const auto it = cam.visible_pixels.find(fit.id);
      fully_seen = fully_seen && it != cam.visible_pixels.end() && it->second >= 1000;
    }
    const double margin = scene->findObject(fit.id) ? scene->findObject(fit.id)->margin_m : 0.0;
    render::TrueBox fitted;
    fitted.center_m = fit.box.center_base;
    fitted.R_base_box = fit.box.R_base_box;
    fitted.size_m = fit.box.size_m;
    render::TrueBox without_margin = fitted;
    without_margin.size_m.array() -= 2 * margin;

    // the true surface's tight box in the fitted orientation
    const auto samples = render::sampleSurface(*object, 20000, 42);
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = Eigen::Vector3d::Constant(-1e9);
    std::size_t inside = 0;
    for (const auto& p : samples) {
      const Eigen::Vector3d local = fitted.R_base_box.transpose() * p;
      lo = lo.cwiseMin(local);
      hi = hi.cwiseMax(local);
      inside += fitted.contains(p, 0.003) ? 1 : 0;  // the surface tolerance
    }
    render::TrueBox tight;
    tight.R_base_box = fitted.R_base_box;
    tight.center_m = fitted.R_base_box * ((lo + hi) / 2);
    tight.size_m = hi - lo;
    const double iou = render::boxIoU(without_margin, tight);
    const double tolerance_m = 0.003;
    const double iou_bound = (tight.size_m.array() / (tight.size_m.array() + 2 * tolerance_m)).prod();
    const double orientation = tight.volume() / object->trueBox().volume();
    const double surface = static_cast<double>(inside) / static_cast<double>(samples.size());
    std::printf("%-12s %8.3f %8.3f %12.3f %9.2f%% %10zu%s\n", fit.name.c_str(), iou, iou_bound, orientation, 100 * surface,
                fit.views, fully_seen ? "" : "  (not fully seen: not asserted)");
    if (!fully_seen) continue;
    ++checked;
    EXPECT_GE(iou, iou_bound) << fit.name;
    EXPECT_LE(orientation, 1.10) << fit.name;
    EXPECT_GE(surface, 0.99) << fit.name;
  }
  EXPECT_GE(checked, 4);  // the scene is built so that most obstacles are seen by all cameras
}


// Every box covers its object (perception/README.md#every-box-covers-its-silhouettes): on the bundled
// renders, an obstacle that two or more cameras see is contained whole: at least 99.5% of its true
// surface inside the box (its margin removed) and no surface point more than 1 mm outside it; and
// the boxes together grow by at most 10% over the pipeline without the multi-view stages
// (consistency and silhouette cover off: the boxes of points alone). With every object pixel
// (tangent scene) and with every other one in u and v (object_stride_px 2, tangent live's default).
class SceneCover : public ::testing::TestWithParam<std::tuple<std::string, int>> {};

TEST_P(SceneCover, EveryBoxHoldsItsWholeObject) {
  const std::string name = std::get<0>(GetParam());
  auto scene = perception::readSceneDescription(kScenes + name);
  ASSERT_TRUE(scene) << scene.message();
  auto views = perception::loadViews(*scene);
  ASSERT_TRUE(views) << views.message();
  auto truth = render::readGroundTruth(kScenes + name + "/ground_truth.yaml");
  ASSERT_TRUE(truth) << truth.message();
  perception::PipelineOptions options;
  options.object_stride_px = std::get<1>(GetParam());
  auto result = perception::runScenePipeline(*scene, *views, options);
  ASSERT_TRUE(result) << result.message();
  perception::PipelineOptions points_only = options;
  points_only.multiview_consistency = false;
  points_only.silhouette_cover = false;
  points_only.support_depth_m = 0.0;
  points_only.table_band_m = -1e9;  // today's pipeline kept every point above the table
  auto before = perception::runScenePipeline(*scene, *views, points_only);
  ASSERT_TRUE(before) << before.message();
  double volume = 0, volume_before = 0;
  int checked = 0, hulls = 0;
  std::printf("%-14s %9s %12s %8s %20s\n", "object", "inside", "worst (mm)", "views", "method");
  for (const auto& fit : result->fits) {
    const auto* object = truth->findObject(fit.id);
    ASSERT_NE(object, nullptr) << fit.name;
    const double margin = scene->findObject(fit.id) ? scene->findObject(fit.id)->margin_m : 0.0;
    perception::OrientedBox box = fit.box;
    box.size_m.array() -= 2 * margin;
    const auto samples = render::sampleSurface(*object, 20000, 7);
    std::size_t inside = 0;
    double worst = 0;
    for (const auto& p : samples) {
      const Eigen::Vector3d local = (box.R_base_box.transpose() * (p - box.center_base)).cwiseAbs() - box.size_m / 2;
      worst = std::max(worst, local.maxCoeff());
      inside += local.maxCoeff() <= 0 ? 1 : 0;
    }
    const double share = static_cast<double>(inside) / static_cast<double>(samples.size());
    std::printf("%-14s %8.2f%% %12.2f %8zu %20s\n", fit.name.c_str(), 100 * share, 1e3 * worst, fit.views,
                constraints::toString(fit.source.method));
    const bool without_depth = object->material.type != render::Material::kOpaque;
    if (without_depth) {
      // transparent, dark, specular: their depth is not theirs, so no box of points may stand
      // for them; seen by three or more cameras, the hull holds them whole within 2.5x their box
      EXPECT_EQ(fit.source.method, constraints::BoxSourceMethod::kHull) << fit.name;
      const double ratio = box.volume() / object->trueBox().volume();
      std::printf("%-14s %9s volume %.2fx its true box\n", "", "", ratio);
      if (fit.views >= 3) {
        ++hulls;
        EXPECT_GE(share, 0.995) << fit.name;
        EXPECT_LE(worst, 0.001) << fit.name;
        EXPECT_LE(ratio, 2.5) << fit.name;
      }
      continue;
    }
    volume += fit.box.volume();
    for (const auto& b : before->fits)
      if (b.id == fit.id) volume_before += b.box.volume();
    if (fit.views < 2) continue;
    ++checked;
    EXPECT_GE(share, 0.995) << fit.name;
    EXPECT_LE(worst, 0.001) << fit.name;
  }
  std::printf("box volume %.3f l, %.3f l without the multi-view stages (+%.1f%%)\n", 1e3 * volume, 1e3 * volume_before,
              100 * (volume / volume_before - 1));
  EXPECT_GE(checked, 2);
  EXPECT_LE(volume, 1.10 * volume_before);
  // every object the renderer made without a usable depth got a hull
  std::size_t expected_hulls = 0;
  for (const auto& o : truth->objects)
    expected_hulls += o.material.type != render::Material::kOpaque && o.role == perception::ObjectRole::kObstacle ? 1 : 0;
  EXPECT_EQ(static_cast<std::size_t>(hulls), expected_hulls);
}

INSTANTIATE_TEST_SUITE_P(Bundled, SceneCover,
                         ::testing::Combine(::testing::Values("tabletop_3cam", "tabletop_small", "tabletop_glass_4cam"),
                                            ::testing::Values(1, 2)),
                         [](const ::testing::TestParamInfo<SceneCover::ParamType>& param_info) {
                           return std::get<0>(param_info.param) + "_stride" + std::to_string(std::get<1>(param_info.param));
                         });

}  // namespace
}  // namespace tangent
