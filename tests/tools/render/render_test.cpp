// The renderer end to end: depth of known planes, masks against projected ground truth, the
// noise model's statistics, extrinsic errors, determinism, the written scene folder read back
// through perception, ground truth, materials (transparent, dark, specular), spec errors with
// file:line:key, and the bundled scenes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "tangent/perception/scene_description.hpp"
#include "tangent/render/render.hpp"
#include "test_util.hpp"

namespace tangent::render {
namespace {

namespace fs = std::filesystem;
using test::expectSameFolders;
using test::filesUnder;
using test::readBytes;
using test::TempDir;
using test::writeFile;

RenderSpec parse(const std::string& text, const std::string& file = "spec.yaml") {
  auto spec = parseRenderSpec(text, file);
  EXPECT_TRUE(spec) << spec.message();
  return spec ? std::move(spec).value() : RenderSpec{};
}

// a camera straight above a large table (depth = eye height - table height everywhere) and a
// tilted, distorted one
const char* kPlaneSpec = R"(format: tangent/render
version: 1
table: {height: 0.1, center: [0, 0], size: [10, 10], thickness: 0.05}
cameras:
  - {name: down, width: 200, height: 200, K: [500, 0, 100, 0, 500, 100, 0, 0, 1], depth_scale: 0.001,
     look_at: {eye: [0, 0, 1.1], target: [0, 0, 0], up: [1, 0, 0]}}
  - {name: tilted, width: 80, height: 60, K: [60, 0, 41, 0, 62, 29, 0, 0, 1], depth_scale: 0.001,
     distortion: {model: plumb_bob, coeffs: [0.1, -0.05, 0.001, 0.002, 0.01]},
     look_at: {eye: [0.3, -0.2, 0.9], target: [0.1, 0.1, 0.1], up: [0, 0, 1]}}
objects: []
)";

TEST(RenderDepth, PlaneSeenStraightOn) {
  const RenderSpec spec = parse(kPlaneSpec);
  const CleanView view = renderClean(spec, 0);
  ASSERT_EQ(view.depth_m.size(), 200u * 200u);
  // the optical axis is perpendicular to the table: depth along it is the same at every pixel
  for (double z : view.depth_m) ASSERT_NEAR(z, 1.0, 1e-12);
  for (auto id : view.ids) ASSERT_EQ(id, 0);
}

TEST(RenderDepth, TiltedDistortedCameraHitsThePlaneAtEachPixel) {
  const RenderSpec spec = parse(kPlaneSpec);
  const calib::CameraModel& cam = spec.cameras[1].model;
  const CleanView view = renderClean(spec, 1);
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      const double z = view.depth_m[static_cast<std::size_t>(v) * view.width + u];
      ASSERT_GT(z, 0);
      // the pixel's 3-D point lies on the table top, and projects (forward distortion) back onto it
      const Eigen::Vector3d p_base = cam.T_base_camera * cam.unproject(Eigen::Vector2d(u, v), z);
      ASSERT_NEAR(p_base.z(), 0.1, 1e-9) << u << "," << v;
      const auto pixel = cam.project(cam.T_base_camera.inverse() * p_base);
      ASSERT_TRUE(pixel);
      ASSERT_NEAR((*pixel - Eigen::Vector2d(u, v)).norm(), 0, 1e-6);
    }
  }
}

// Many small objects scattered in and around two cameras' views (one distorted, one with an
// object around its eye), posed at random: the tiled cull must skip only objects whose bounding
// sphere misses every ray of a tile, so each pixel agrees with a cast against every object.
RenderSpec scatteredSpec(std::uint64_t seed) {
  RenderSpec spec = parse(std::string(kPlaneSpec).substr(0, std::string(kPlaneSpec).find("objects:")) +
                          "objects:\n  - {id: 1, name: s, shape: sphere, radius: 0.03, pose: {x: 0, y: 0}}\n"
                          "  - {id: 2, name: b, shape: box, size: [0.05, 0.02, 0.08], pose: {x: 0.3, y: 0}}\n"
                          "  - {id: 3, name: c, shape: cylinder, radius: 0.015, height: 0.1, pose: {x: -0.3, y: 0}}\n");
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> xy(-0.6, 0.6), z(0.1, 1.2), angle(-M_PI, M_PI);
  const std::vector<RenderObject> shapes = spec.objects;
  spec.objects.clear();
  for (int k = 0; k < 60; ++k) {
    RenderObject o = shapes[static_cast<std::size_t>(k) % shapes.size()];
    o.id = k + 1;
    o.T_base_object = Eigen::Translation3d(xy(rng), xy(rng), z(rng)) *
                      Eigen::AngleAxisd(angle(rng), Eigen::Vector3d(xy(rng), xy(rng), 1).normalized());
    spec.objects.push_back(o);
  }
  // a sphere around the tilted camera's eye: inside its bounding sphere, every tile must test it
  RenderObject around = shapes[0];
  around.id = 61;
  around.radius_m = 0.05;
  around.T_base_object = Eigen::Translation3d(spec.cameras[1].model.T_base_camera.translation() + Eigen::Vector3d(0.04, 0, 0)) *
                         Eigen::Isometry3d::Identity();
  spec.objects.push_back(around);
  return spec;
}

TEST(RenderCull, EveryPixelAgreesWithACastAgainstEveryObject) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const RenderSpec spec = scatteredSpec(seed);
    for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
      const calib::CameraModel& cam = spec.cameras[c].model;
      const CleanView view = renderClean(spec, c);
      long object_pixels = 0;
      for (int v = 0; v < view.height; ++v) {
        for (int u = 0; u < view.width; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * view.width + u;
          const Eigen::Vector2d xy = cam.undistortNormalized(Eigen::Vector2d(u, v));
          const Ray ray{cam.T_base_camera.translation(), cam.T_base_camera.linear() * Eigen::Vector3d(xy.x(), xy.y(), 1.0)};
          std::optional<Hit> best;
          long long id = 0;
          for (const auto& o : spec.objects)
            if (auto hit = o.intersect(ray); hit && (!best || hit->t < best->t)) best = hit, id = o.id;
          if (view.ids[i] != 0) {
            ++object_pixels;
            ASSERT_EQ(view.ids[i], id) << "seed " << seed << " camera " << c << " pixel " << u << "," << v;
            ASSERT_EQ(view.depth_m[i], best->t) << "seed " << seed << " camera " << c << " pixel " << u << "," << v;
          } else if (best) {
            // the table in front of the nearest object
            ASSERT_GT(view.depth_m[i], 0) << "seed " << seed << " camera " << c << " pixel " << u << "," << v;
            ASSERT_LE(view.depth_m[i], best->t) << "seed " << seed << " camera " << c << " pixel " << u << "," << v;
          }
        }
      }
      EXPECT_GT(object_pixels, 200) << "seed " << seed << " camera " << c;  // objects are in view
    }
  }
}

TEST(RenderCull, FrameRendererDrawsWhatRenderCleanDraws) {
  RenderSpec spec = scatteredSpec(4);
  const FrameRenderer renderer(spec);
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> step(-0.05, 0.05);
  for (int frame = 0; frame < 3; ++frame) {
    for (auto& o : spec.objects) o.T_base_object.translation() += Eigen::Vector3d(step(rng), step(rng), step(rng));
    if (frame == 2)  // a camera that moved: cast again, never drawn with stale rays
      spec.cameras[0].model.T_base_camera.translation() += Eigen::Vector3d(0.1, 0, 0);
    for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
      const CleanView a = renderer.render(spec, c), b = renderClean(spec, c);
      EXPECT_EQ(a.depth_m, b.depth_m) << "frame " << frame << " camera " << c;
      EXPECT_EQ(a.ids, b.ids) << "frame " << frame << " camera " << c;
      EXPECT_EQ(a.rgb, b.rgb) << "frame " << frame << " camera " << c;
      EXPECT_EQ(a.visible_pixels, b.visible_pixels) << "frame " << frame << " camera " << c;
    }
  }
}

TEST(RenderMask, SphereSilhouetteAreaIsAnalytic) {
  const RenderSpec spec = parse(R"(format: tangent/render
version: 1
table: {height: 0.1, center: [0, 0], size: [10, 10], thickness: 0.05}
cameras:
  - {name: down, width: 200, height: 200, K: [500, 0, 100, 0, 500, 100, 0, 0, 1], depth_scale: 0.001,
     look_at: {eye: [0, 0, 1.1], target: [0, 0, 0], up: [1, 0, 0]}}
objects:
  - {id: 9, name: ball, shape: sphere, radius: 0.05, pose: {x: 0, y: 0}}
)");
  const CleanView view = renderClean(spec, 0);
  // centred on the optical axis at distance d: the silhouette is a disc of radius f r / sqrt(d^2 - r^2)
  const double d = 1.1 - 0.15, r = 0.05, rho = 500 * r / std::sqrt(d * d - r * r);
  EXPECT_NEAR(static_cast<double>(view.visible_pixels.at(9)), M_PI * rho * rho, 0.01 * M_PI * rho * rho);
  EXPECT_EQ(view.ids[100 * 200 + 100], 9);
  EXPECT_NEAR(view.depth_m[100 * 200 + 100], d - r, 1e-3);  // the pixel centre is 0.5 px off the axis
}

const std::string kSmallSpec = std::string(TANGENT_SOURCE_DIR) + "/data/scenes/tabletop_small.render.yaml";

RenderSpec smallSpec() {
  auto spec = readRenderSpec(kSmallSpec);
  EXPECT_TRUE(spec) << spec.message();
  return spec ? std::move(spec).value() : RenderSpec{};
}

TEST(RenderMask, AgreesWithProjectedTrueSurfaces) {
  const RenderSpec spec = smallSpec();
  ASSERT_EQ(spec.cameras.size(), 2u);
  for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
    const CleanView view = renderClean(spec, c);
    const calib::CameraModel& cam = spec.cameras[c].model;
    const Eigen::Isometry3d T_camera_base = cam.T_base_camera.inverse();
    for (const auto& o : spec.objects) {
      // a true surface point whose pixel sees it at its own depth is visible: the mask says whose
      int checked = 0, agree = 0;
      for (const auto& p : sampleSurface(o, 20000, 17)) {
        const Eigen::Vector3d p_camera = T_camera_base * p;
        const auto pixel = cam.project(p_camera);
        if (!pixel) continue;
        const long u = std::lround(pixel->x()), v = std::lround(pixel->y());
        if (u < 0 || v < 0 || u >= view.width || v >= view.height) continue;
        const std::size_t i = static_cast<std::size_t>(v) * view.width + static_cast<std::size_t>(u);
        if (std::abs(view.depth_m[i] - p_camera.z()) > 0.002) continue;
        ++checked;
        if (view.ids[i] == o.id) ++agree;
      }
      EXPECT_GT(checked, 500) << o.name << " in " << cam.name;
      EXPECT_GE(agree, 0.99 * checked) << o.name << " in " << cam.name;
    }
  }
}

TEST(RenderMask, EveryMaskedPixelLiesOnItsObject) {
  const RenderSpec spec = smallSpec();
  const CleanView view = renderClean(spec, 0);
  const calib::CameraModel& cam = spec.cameras[0].model;
  std::map<long long, TrueBox> boxes;
  for (const auto& o : spec.objects) boxes[o.id] = o.trueBox();
  long long counted = 0;
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * view.width + u;
      if (view.ids[i] == 0) continue;
      const RenderObject* o = nullptr;
      for (const auto& obj : spec.objects)
        if (obj.id == view.ids[i]) o = &obj;
      ASSERT_NE(o, nullptr);
      const Eigen::Vector3d p = o->T_base_object.inverse() * (cam.T_base_camera * cam.unproject(Eigen::Vector2d(u, v), view.depth_m[i]));
      double distance = 0;
      if (o->shape == Shape::kBox) distance = std::abs((p.cwiseAbs() - o->size_m / 2).maxCoeff());
      if (o->shape == Shape::kSphere) distance = std::abs(p.norm() - o->radius_m);
      if (o->shape == Shape::kCylinder)
        distance = std::abs(std::max(std::hypot(p.x(), p.y()) - o->radius_m, std::abs(p.z()) - o->height_m / 2));
      // a mesh point: a ray from just outside along the view direction meets the mesh there
      if (o->shape == Shape::kMesh) {
        const Eigen::Vector3d d = o->T_base_object.linear().transpose() * (cam.T_base_camera.linear() *
                                  Eigen::Vector3d(cam.undistortNormalized(Eigen::Vector2d(u, v)).homogeneous()));
        const auto hit = o->mesh->intersect({p - 1e-4 * d, d}, 0.0);
        distance = hit ? std::abs(hit->t - 1e-4) * d.norm() : 1.0;
        if (!boxes.at(o->id).contains(o->T_base_object * p, 1e-9)) distance = 1.0;
      }
      ASSERT_LT(distance, 1e-9) << o->name << " at " << u << "," << v;
      ++counted;
    }
  }
  long long expected = 0;
  for (const auto& [id, n] : view.visible_pixels) expected += n;
  EXPECT_EQ(counted, expected);
  EXPECT_GT(counted, 1000);
}

TEST(RenderNoise, DepthSigmaGrowsWithDistanceSquared) {
  NoiseModel noise;
  noise.sigma_a_m = 0.001;
  noise.sigma_b_per_m = 0.002;
  noise.max_depth_m = 100;
  for (double z : {0.5, 1.0, 2.0, 3.0}) {
    CleanView flat;
    flat.width = flat.height = 200;
    flat.depth_m.assign(200 * 200, z);
    const auto noisy = applyNoise(flat, noise, 42 + static_cast<std::uint64_t>(z * 10));
    double sum = 0, sum2 = 0;
    for (double d : noisy) {
      sum += d - z;
      sum2 += (d - z) * (d - z);
    }
    const double n = static_cast<double>(noisy.size());
    const double mean = sum / n, sigma = std::sqrt(sum2 / n - mean * mean);
    // the standard error of a standard deviation from 40000 samples is 0.35 %
    EXPECT_NEAR(sigma, noise.sigma(z), 0.02 * noise.sigma(z)) << "z = " << z;
    EXPECT_NEAR(mean, 0.0, 5 * noise.sigma(z) / std::sqrt(n)) << "z = " << z;
  }
}

TEST(RenderNoise, DropoutFractionAndDepthRange) {
  NoiseModel noise;
  noise.dropout = 0.05;
  CleanView flat;
  flat.width = flat.height = 200;
  flat.depth_m.assign(200 * 200, 1.0);
  auto noisy = applyNoise(flat, noise, 1);
  const double dropped = static_cast<double>(std::count(noisy.begin(), noisy.end(), 0.0)) / noisy.size();
  EXPECT_NEAR(dropped, 0.05, 4 * std::sqrt(0.05 * 0.95 / noisy.size()));
  noise.dropout = 0;
  noise.max_depth_m = 0.9;
  noisy = applyNoise(flat, noise, 1);
  EXPECT_EQ(std::count(noisy.begin(), noisy.end(), 0.0), static_cast<long>(noisy.size()));
}

TEST(RenderNoise, FlyingPixelsLieBetweenTheTwoSidesOfAnEdge) {
  // a raised square (depth 0.8) on a plane (depth 1.0)
  CleanView step;
  step.width = step.height = 100;
  step.depth_m.assign(100 * 100, 1.0);
  for (int v = 30; v < 70; ++v)
    for (int u = 30; u < 70; ++u) step.depth_m[static_cast<std::size_t>(v) * 100 + u] = 0.8;
  NoiseModel noise;
  noise.edge_width_px = 2;
  noise.flying_probability = 1.0;
  const auto flying = applyNoise(step, noise, 3);
  int moved = 0;
  for (int v = 0; v < 100; ++v) {
    for (int u = 0; u < 100; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * 100 + u;
      // near an edge: the other side lies within the 5x5 window (Chebyshev distance <= 2)
      const bool inside = u >= 30 && u < 70 && v >= 30 && v < 70;
      const int to_outside = std::min({u - 30, 69 - u, v - 30, 69 - v}) + 1;
      const int to_square = std::max({30 - u, u - 69, 30 - v, v - 69, 0});
      const bool near = inside ? to_outside <= 2 : to_square <= 2;
      ASSERT_GE(flying[i], 0.8);
      ASSERT_LE(flying[i], 1.0);
      if (!near) {
        ASSERT_EQ(flying[i], step.depth_m[i]) << u << "," << v;
      }
      if (flying[i] != step.depth_m[i]) ++moved;
    }
  }
  EXPECT_GT(moved, 300);  // about 16 border rows of 40 px
  noise.flying_probability = 0;
  noise.edge_dropout = 1.0;
  const auto dropped = applyNoise(step, noise, 3);
  EXPECT_EQ(dropped[29 * 100 + 50], 0.0);  // just outside the top edge
  EXPECT_EQ(dropped[30 * 100 + 50], 0.0);  // just inside
  EXPECT_EQ(dropped[50 * 100 + 50], 0.8);  // far from every edge
}

TEST(RenderNoise, ExtrinsicErrorHasTheStatedSize) {
  NoiseModel noise;
  noise.extrinsic_translation_m = 0.003;
  noise.extrinsic_rotation_rad = 0.3 * M_PI / 180;
  const Eigen::Isometry3d T = Eigen::Translation3d(0.4, 0.8, 0.6) * Eigen::AngleAxisd(1.0, Eigen::Vector3d(1, 2, 3).normalized());
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const Eigen::Isometry3d written = perturbExtrinsic(T, noise, seed);
    EXPECT_NEAR((written.translation() - T.translation()).norm(), 0.003, 1e-12);
    EXPECT_NEAR(Eigen::AngleAxisd(T.linear().transpose() * written.linear()).angle(), noise.extrinsic_rotation_rad, 1e-9);
  }
  EXPECT_FALSE(perturbExtrinsic(T, noise, 1).isApprox(perturbExtrinsic(T, noise, 2)));
}

TEST(RenderNoise, QuantizeRoundsAndDropsOutOfRange) {
  const auto q = quantizeDepth({0.0, 1.2344, 1.2346, 70.0, -1.0}, 0.001);
  EXPECT_EQ(q, (std::vector<std::uint16_t>{0, 1234, 1235, 0, 0}));
}

TEST(RenderScene, DeterministicAndSeeded) {
  TempDir tmp;
  const RenderSpec spec = smallSpec();
  ASSERT_TRUE(renderScene(spec, tmp / "a", MaskLayout::kPalette, false));
  ASSERT_TRUE(renderScene(spec, tmp / "b", MaskLayout::kPalette, false));
  expectSameFolders(tmp.path() / "a", tmp.path() / "b");
  RenderSpec other = spec;
  other.seed += 1;
  ASSERT_TRUE(renderScene(other, tmp / "c", MaskLayout::kPalette, false));
  EXPECT_NE(readBytes(tmp.path() / "a/left/depth/000000.png"), readBytes(tmp.path() / "c/left/depth/000000.png"));
  EXPECT_EQ(readBytes(tmp.path() / "a/left/masks/000000.png"), readBytes(tmp.path() / "c/left/masks/000000.png"));
}

TEST(RenderScene, BundledScenesAreUpToDate) {
  // the committed renders must be what this renderer makes of their specs
  TempDir tmp;
  for (const std::string name : {"tabletop_small", "tabletop_3cam", "tabletop_glass_4cam", "moving_box"}) {
    const std::string dir = std::string(TANGENT_SOURCE_DIR) + "/data/scenes/";
    auto spec = readRenderSpec(dir + name + ".render.yaml");
    ASSERT_TRUE(spec) << spec.message();
    ASSERT_TRUE(renderScene(*spec, tmp / name, MaskLayout::kPalette, false));
    expectSameFolders(tmp.path() / name, dir + name);
  }
}

TEST(RenderScene, WritesTheSceneFolderContract) {
  TempDir tmp;
  const RenderSpec spec = smallSpec();
  const std::string out = tmp / "scene";
  auto summary = renderScene(spec, out, MaskLayout::kPalette, false);
  ASSERT_TRUE(summary) << summary.message();

  // scene.yaml reads back through perception with the written (perturbed) extrinsics
  auto scene = perception::readSceneDescription(out);
  ASSERT_TRUE(scene) << scene.message();
  ASSERT_EQ(scene->cameras.size(), spec.cameras.size());
  for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
    const auto& read = scene->cameras[c];
    const auto& want = spec.cameras[c];
    EXPECT_EQ(read.model.name, want.model.name);
    EXPECT_EQ(read.model.K, want.model.K);
    EXPECT_EQ(read.model.distortion, want.model.distortion);
    EXPECT_EQ(read.model.distortion_model, want.model.distortion_model);
    EXPECT_EQ(read.depth_scale_m, want.depth_scale_m);
    EXPECT_TRUE(read.model.T_base_camera.isApprox(want.T_base_camera_written, 1e-15));
    EXPECT_FALSE(read.model.T_base_camera.isApprox(want.model.T_base_camera, 1e-6));  // perturbed
  }
  EXPECT_EQ(scene->frames, spec.frames);
  ASSERT_EQ(scene->objects.size(), spec.objects.size());
  EXPECT_EQ(scene->role(1), perception::ObjectRole::kTarget);
  EXPECT_EQ(scene->findObject(2)->margin_m, 0.01);

  // images: uint16 depth in the camera's units, palette masks equal to the clean ids
  for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
    const std::string cam = spec.cameras[c].model.name;
    auto depth = readPng(out + "/" + cam + "/depth/000000.png");
    auto mask = readPng(out + "/" + cam + "/masks/000000.png");
    auto rgb = readPng(out + "/" + cam + "/rgb/000000.png");
    ASSERT_TRUE(depth && mask && rgb);
    EXPECT_EQ(depth->kind, PngKind::kGray16);
    EXPECT_EQ(mask->kind, PngKind::kPalette8);
    EXPECT_EQ(rgb->kind, PngKind::kRgb8);
    EXPECT_EQ(mask->palette, davisPalette());
    const CleanView& view = summary->views[c];
    ASSERT_EQ(mask->samples.size(), view.ids.size());
    EXPECT_TRUE(std::equal(view.ids.begin(), view.ids.end(), mask->samples.begin()));
    // measured depth stays within 5 sigma (+ 1 mm quantisation) of the clean depth, except for
    // flying pixels at edges
    std::size_t near = 0, valid = 0;
    for (std::size_t i = 0; i < view.depth_m.size(); ++i) {
      if (depth->samples[i] == 0) continue;
      ++valid;
      if (std::abs(depth->samples[i] * 0.001 - view.depth_m[i]) < 5 * spec.noise.sigma(view.depth_m[i]) + 0.001) ++near;
    }
    EXPECT_GT(valid, view.depth_m.size() / 2);
    EXPECT_GT(near, 0.98 * valid);
  }

  // ground truth: true poses, boxes and pixel counts; the mesh travels with it
  auto truth = readGroundTruth(out);
  ASSERT_TRUE(truth) << truth.message();
  ASSERT_EQ(truth->objects.size(), spec.objects.size());
  for (const auto& o : spec.objects) {
    const RenderObject* t = truth->findObject(o.id);
    ASSERT_NE(t, nullptr);
    EXPECT_EQ(t->shape, o.shape);
    EXPECT_TRUE(t->T_base_object.isApprox(o.T_base_object, 1e-15));
    EXPECT_TRUE(t->trueBox().center_m.isApprox(o.trueBox().center_m, 1e-12)) << o.name;
    EXPECT_NEAR(t->trueBox().volume(), o.trueBox().volume(), 1e-12) << o.name;
    EXPECT_NEAR(t->surfaceArea(), o.surfaceArea(), 1e-12) << o.name;
    for (std::size_t c = 0; c < spec.cameras.size(); ++c)
      EXPECT_EQ(truth->findCamera(spec.cameras[c].model.name)->visible_pixels.at(o.id), summary->views[c].visible_pixels.at(o.id));
  }
  for (const auto& c : spec.cameras) {
    EXPECT_TRUE(truth->findCamera(c.model.name)->T_base_camera.isApprox(c.model.T_base_camera, 1e-15));
    EXPECT_TRUE(truth->findCamera(c.model.name)->T_base_camera_written.isApprox(c.T_base_camera_written, 1e-15));
  }
  EXPECT_EQ(truth->findObject(4)->shape, Shape::kMesh);
  ASSERT_TRUE(truth->findObject(4)->mesh);
}

TEST(RenderScene, AFrameRateWritesTimestamps) {
  TempDir tmp;
  RenderSpec spec = smallSpec();
  spec.frames = {"000000", "000001", "000002"};
  spec.frame_rate_hz = 30;
  auto summary = renderScene(spec, tmp / "scene", MaskLayout::kPalette, false);
  ASSERT_TRUE(summary) << summary.message();
  EXPECT_NE(std::find(summary->files.begin(), summary->files.end(), "timestamps.csv"), summary->files.end());
  auto scene = perception::readSceneDescription(tmp / "scene");
  ASSERT_TRUE(scene) << scene.message();
  EXPECT_EQ(scene->timestamps_file, "timestamps.csv");
  ASSERT_EQ(scene->stamps_s.size(), 3u);
  for (std::size_t f = 0; f < 3; ++f)
    for (std::size_t c = 0; c < spec.cameras.size(); ++c) EXPECT_EQ(scene->stamps_s[f][c], static_cast<double>(f) / 30);
  // without a rate: no timestamps
  spec.frame_rate_hz = 0;
  ASSERT_TRUE(renderScene(spec, tmp / "plain", MaskLayout::kPalette, false));
  EXPECT_FALSE(std::filesystem::exists(tmp / "plain" + "/timestamps.csv"));
  EXPECT_TRUE(perception::readSceneDescription(tmp / "plain")->stamps_s.empty());
  // and the spec refuses a rate that is not positive
  const auto bad = parseRenderSpec("format: tangent/render\nversion: 1\nframe_rate: 0\ncameras: []\n", "spec.yaml");
  ASSERT_FALSE(bad);
  bool named = false;
  for (const auto& d : bad.errors()) named |= d.key == "frame_rate" && d.line == 3;
  EXPECT_TRUE(named) << bad.message();
}

TEST(RenderTruth, BundledDefaultSceneSeesEveryObject) {
  auto truth = readGroundTruth(std::string(TANGENT_SOURCE_DIR) + "/data/scenes/tabletop_3cam");
  ASSERT_TRUE(truth) << truth.message();
  ASSERT_EQ(truth->cameras.size(), 3u);
  ASSERT_GE(truth->objects.size(), 6u);
  int targets = 0;
  for (const auto& o : truth->objects) {
    targets += o.role == perception::ObjectRole::kTarget;
    int cameras = 0;
    for (const auto& c : truth->cameras) cameras += c.visible_pixels.at(o.id) > 500;
    EXPECT_GE(cameras, 2) << o.name;
    for (const auto& c : truth->cameras) EXPECT_GT(c.visible_pixels.at(o.id), 0) << o.name << " in " << c.name;
    // standing on the table top (z = 0): the true box's lowest corner is on it
    const TrueBox box = o.trueBox();
    EXPECT_NEAR(box.center_m.z() - box.size_m.z() / 2, truth->table.height_m, 1e-6) << o.name;
  }
  EXPECT_EQ(targets, 1);
}

TEST(RenderTruth, ErrorsNameFileLineAndKey) {
  TempDir tmp;
  ASSERT_TRUE(renderScene(smallSpec(), tmp / "scene", MaskLayout::kPalette, false));
  std::string text = readBytes(tmp.path() / "scene/ground_truth.yaml");
  const std::string good = "radius: 0.04\n";
  const auto at = text.find(good);
  ASSERT_NE(at, std::string::npos);
  const int line = 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(at), '\n'));
  text.replace(at, good.size(), "radius: -0.04\n");
  auto truth = parseGroundTruth(text, "truth.yaml");
  ASSERT_FALSE(truth);
  EXPECT_NE(truth.message().find("truth.yaml:" + std::to_string(line) + ":13: objects[0].radius: must be > 0"),
            std::string::npos)
      << truth.message();
}

TEST(RenderScene, PerObjectMaskLayouts) {
  TempDir tmp;
  const RenderSpec spec = smallSpec();
  ASSERT_TRUE(renderScene(spec, tmp / "binary", MaskLayout::kBinary, false));
  ASSERT_TRUE(renderScene(spec, tmp / "sam2", MaskLayout::kSam2, false));
  const CleanView view = renderClean(spec, 1);
  for (const auto& o : spec.objects) {
    char id[8];
    std::snprintf(id, sizeof id, "%03lld", o.id);
    auto binary = readPng(tmp / ("binary/right/masks/000000/" + std::string(id) + ".png"));
    auto sam2 = readPng(tmp / ("sam2/right/masks/" + std::string(id) + "/000000.png"));
    ASSERT_TRUE(binary && sam2);
    EXPECT_EQ(binary->samples, sam2->samples);
    for (std::size_t i = 0; i < view.ids.size(); ++i) ASSERT_EQ(binary->samples[i], view.ids[i] == o.id ? 255 : 0);
  }
  EXPECT_FALSE(fs::exists(tmp / "binary/right/masks/000000.png"));
}

TEST(RenderScene, FailureLeavesNoOutput) {
  TempDir tmp;
  RenderSpec spec = smallSpec();
  spec.objects[0].id = 300;  // does not fit a palette
  auto failed = renderScene(spec, tmp / "out", MaskLayout::kPalette, false);
  ASSERT_FALSE(failed);
  EXPECT_NE(failed.message().find("palette"), std::string::npos);
  EXPECT_FALSE(fs::exists(tmp / "out"));
  EXPECT_EQ(filesUnder(tmp.path()), std::vector<std::string>{});
  // a folder that holds something else is never replaced
  fs::create_directories(tmp / "occupied");
  writeFile(tmp / "occupied/notes.txt", "mine");
  spec = smallSpec();
  EXPECT_FALSE(renderScene(spec, tmp / "occupied", MaskLayout::kPalette, false));
  auto refused = renderScene(spec, tmp / "occupied", MaskLayout::kPalette, true);
  ASSERT_FALSE(refused);
  EXPECT_NE(refused.message().find("refusing"), std::string::npos);
  EXPECT_EQ(readBytes(tmp / "occupied/notes.txt"), "mine");
  // a previous render is replaced whole
  ASSERT_TRUE(renderScene(spec, tmp / "scene", MaskLayout::kBinary, false));
  ASSERT_TRUE(renderScene(spec, tmp / "scene", MaskLayout::kPalette, true));
  EXPECT_FALSE(fs::exists(tmp / "scene/left/masks/000000"));
  EXPECT_TRUE(fs::exists(tmp / "scene/left/masks/000000.png"));
}

// Materials. A camera looks slightly down at a glass cylinder (id 1) standing in front of an
// opaque wall (id 2), and at a box (id 3) beside it; the tests vary the two materials.
std::string materialSpec(const std::string& glass, const std::string& box, int seed = 5) {
  return "format: tangent/render\nversion: 1\nseed: " + std::to_string(seed) + R"(
table: {height: 0.0, center: [0.5, 0.0], size: [1.0, 1.0]}
floor: {height: -0.75}
cameras:
  - {name: cam, width: 640, height: 480, K: [800, 0, 320, 0, 800, 240, 0, 0, 1], depth_scale: 0.001,
     look_at: {eye: [0.5, -0.6, 0.25], target: [0.52, 0.0, 0.08]}}
objects:
  - {id: 1, name: glass, shape: cylinder, radius: 0.05, height: 0.2, pose: {x: 0.45, y: -0.05}, material: )" +
         glass + R"(}
  - {id: 2, name: wall, shape: box, size: [0.3, 0.04, 0.25], pose: {x: 0.5, y: 0.2}}
  - {id: 3, name: box, shape: box, size: [0.12, 0.12, 0.12], pose: {x: 0.68, y: -0.02, yaw_deg: 30}, material: )" +
         box + "}\n";
}

RenderSpec without(RenderSpec spec, long long id) {
  spec.objects.erase(std::remove_if(spec.objects.begin(), spec.objects.end(),
                                    [&](const RenderObject& o) { return o.id == id; }),
                     spec.objects.end());
  return spec;
}

RenderSpec allOpaque(RenderSpec spec) {
  for (auto& o : spec.objects) o.material = MaterialModel{};
  return spec;
}

TEST(RenderMaterial, TransparentDepthIsWhatIsBehindItAndTheMaskIsUnchanged) {
  const RenderSpec spec = parse(materialSpec("{type: transparent, rim: {probability: 0}, tint: 0}", "opaque"));
  ASSERT_EQ(spec.objects[0].material.type, Material::kTransparent);
  const CleanView view = renderClean(spec, 0);
  const CleanView behind = renderClean(without(spec, 1), 0);  // the glass removed
  const CleanView opaque = renderClean(allOpaque(spec), 0);   // the glass made opaque
  EXPECT_EQ(view.ids, opaque.ids);  // the mask still holds the glass, as if it were opaque
  EXPECT_EQ(view.visible_pixels, opaque.visible_pixels);
  long long glass = 0, wall_behind = 0, table_behind = 0;
  for (std::size_t i = 0; i < view.ids.size(); ++i) {
    ASSERT_EQ(view.depth_m[i], behind.depth_m[i]) << "pixel " << i;
    ASSERT_EQ(view.rgb[3 * i], behind.rgb[3 * i]);  // tint 0: the colour behind, untouched
    if (view.ids[i] != 1) continue;
    ++glass;
    ASSERT_GT(behind.depth_m[i], opaque.depth_m[i]);  // the glass's own surface is nearer
    wall_behind += behind.ids[i] == 2;
    table_behind += behind.ids[i] == 0 && behind.depth_m[i] > 0;
  }
  EXPECT_EQ(glass, view.visible_pixels.at(1));
  EXPECT_GT(glass, 5000);
  EXPECT_GT(wall_behind, 1000);   // through the glass to another object
  EXPECT_GT(table_behind, 100);   // and to the table
  // through the whole noise model: the written depth is that of the scene without the glass
  TempDir tmp;
  ASSERT_TRUE(renderScene(spec, tmp / "glass", MaskLayout::kPalette, false));
  ASSERT_TRUE(renderScene(without(spec, 1), tmp / "none", MaskLayout::kPalette, false));
  ASSERT_TRUE(renderScene(allOpaque(spec), tmp / "opaque", MaskLayout::kPalette, false));
  EXPECT_TRUE(readBytes(tmp.path() / "glass/cam/depth/000000.png") == readBytes(tmp.path() / "none/cam/depth/000000.png"));
  EXPECT_TRUE(readBytes(tmp.path() / "glass/cam/masks/000000.png") == readBytes(tmp.path() / "opaque/cam/masks/000000.png"));
  // a tint colours the glass's pixels
  const CleanView tinted = renderClean(parse(materialSpec("{type: transparent, tint: 0.5}", "opaque")), 0);
  long long changed = 0;
  for (std::size_t i = 0; i < view.ids.size(); ++i) changed += view.ids[i] == 1 && tinted.rgb[3 * i] != view.rgb[3 * i];
  EXPECT_GT(changed, glass / 2);
}

TEST(RenderMaterial, RimReturnsOnlyAtGrazingPixelsAtTheConfiguredRate) {
  const double cos_max = 0.3, probability = 0.3;
  const RenderSpec spec = parse(materialSpec("{type: transparent, rim: {cos_max: 0.3, probability: 0.3}}", "opaque"));
  EXPECT_EQ(spec.objects[0].material.rim_cos_max, cos_max);
  EXPECT_EQ(spec.objects[0].material.rim_probability, probability);
  const CleanView view = renderClean(spec, 0);
  const CleanView behind = renderClean(without(spec, 1), 0);
  const calib::CameraModel& cam = spec.cameras[0].model;
  const RenderObject& glass = spec.objects[0];
  long long grazing = 0, returns = 0;
  for (int v = 0; v < view.height; ++v) {
    for (int u = 0; u < view.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * view.width + u;
      if (view.ids[i] != 1) {
        ASSERT_EQ(view.depth_m[i], behind.depth_m[i]);
        continue;
      }
      // the angle at which this pixel's ray meets the glass, found independently of the renderer
      const Eigen::Vector2d xy = cam.undistortNormalized(Eigen::Vector2d(u, v));
      const Ray ray{cam.T_base_camera.translation(), cam.T_base_camera.linear() * Eigen::Vector3d(xy.x(), xy.y(), 1.0)};
      const auto hit = glass.intersect(ray);
      ASSERT_TRUE(hit);
      const double cos = std::abs(hit->normal.dot(ray.direction.normalized()));
      const bool own = std::abs(view.depth_m[i] - hit->t) < 1e-12;
      ASSERT_TRUE(own || view.depth_m[i] == behind.depth_m[i]) << u << "," << v;
      if (own) {
        ASSERT_LT(cos, cos_max + 1e-9) << "a rim return at a pixel that is not grazing: " << u << "," << v;
        ++returns;
      }
      grazing += cos < cos_max;
    }
  }
  ASSERT_GT(grazing, 1000);
  const double rate = static_cast<double>(returns) / static_cast<double>(grazing);
  EXPECT_NEAR(rate, probability, 4 * std::sqrt(probability * (1 - probability) / static_cast<double>(grazing)))
      << returns << " of " << grazing;
  // probability 1: every grazing pixel returns
  const CleanView all = renderClean(parse(materialSpec("{type: transparent, rim: {probability: 1}}", "opaque")), 0);
  long long all_returns = 0;
  for (std::size_t i = 0; i < all.ids.size(); ++i) all_returns += all.ids[i] == 1 && all.depth_m[i] != behind.depth_m[i];
  EXPECT_NEAR(static_cast<double>(all_returns), static_cast<double>(grazing), 0.002 * static_cast<double>(grazing));
}

TEST(RenderMaterial, DarkHasNoDepthInItsMask) {
  const RenderSpec spec = parse(materialSpec("opaque", "dark"));
  ASSERT_EQ(spec.objects[2].material.type, Material::kDark);
  EXPECT_EQ(spec.objects[2].material.dark_returns, 0.0);  // the default: no returns at all
  const CleanView view = renderClean(spec, 0);
  const CleanView opaque = renderClean(allOpaque(spec), 0);
  EXPECT_EQ(view.ids, opaque.ids);
  EXPECT_EQ(view.visible_pixels, opaque.visible_pixels);
  ASSERT_GT(view.visible_pixels.at(3), 3000);
  for (std::size_t i = 0; i < view.ids.size(); ++i) ASSERT_EQ(view.depth_m[i], view.ids[i] == 3 ? 0.0 : opaque.depth_m[i]);
  // the written depth (noise, flying pixels and all) has no measurement on the box
  TempDir tmp;
  ASSERT_TRUE(renderScene(spec, tmp / "dark", MaskLayout::kPalette, false));
  auto depth = readPng(tmp / "dark/cam/depth/000000.png");
  ASSERT_TRUE(depth);
  for (std::size_t i = 0; i < view.ids.size(); ++i)
    if (view.ids[i] == 3) {
      ASSERT_EQ(depth->samples[i], 0) << "pixel " << i;
    }
  // an optional share of random returns, at the true depth
  const CleanView some = renderClean(parse(materialSpec("opaque", "{type: dark, returns: 0.1}")), 0);
  long long returned = 0;
  for (std::size_t i = 0; i < some.ids.size(); ++i) {
    if (some.ids[i] != 3 || some.depth_m[i] == 0) continue;
    ASSERT_EQ(some.depth_m[i], opaque.depth_m[i]);
    ++returned;
  }
  const double n = static_cast<double>(view.visible_pixels.at(3));
  EXPECT_NEAR(static_cast<double>(returned) / n, 0.1, 4 * std::sqrt(0.1 * 0.9 / n));
}

TEST(RenderMaterial, SpecularPixelsReadFarBehindTheSurface) {
  const RenderSpec spec = parse(materialSpec("opaque", "{type: specular, share: 0.3, behind: [0.1, 1.0]}"));
  const CleanView view = renderClean(spec, 0);
  const CleanView opaque = renderClean(allOpaque(spec), 0);
  EXPECT_EQ(view.ids, opaque.ids);
  long long far = 0, offsets_low = 0;
  double sum = 0;
  std::vector<std::size_t> far_pixels;
  for (std::size_t i = 0; i < view.ids.size(); ++i) {
    if (view.ids[i] != 3) {
      ASSERT_EQ(view.depth_m[i], opaque.depth_m[i]);
      continue;
    }
    if (view.depth_m[i] == opaque.depth_m[i]) continue;  // at the true depth
    const double behind = view.depth_m[i] - opaque.depth_m[i];
    ASSERT_GE(behind, 0.1 - 1e-12) << "pixel " << i;
    ASSERT_LE(behind, 1.0 + 1e-12) << "pixel " << i;
    sum += behind;
    offsets_low += behind < 0.55;
    far_pixels.push_back(i);
    ++far;
  }
  const double n = static_cast<double>(view.visible_pixels.at(3));
  ASSERT_GT(n, 3000);
  EXPECT_NEAR(static_cast<double>(far) / n, 0.3, 4 * std::sqrt(0.3 * 0.7 / n));
  // uniform in [0.1, 1.0]: mean 0.55 (sd 0.26), half below it
  EXPECT_NEAR(sum / static_cast<double>(far), 0.55, 4 * 0.26 / std::sqrt(static_cast<double>(far)));
  EXPECT_NEAR(static_cast<double>(offsets_low) / static_cast<double>(far), 0.5, 4 * 0.5 / std::sqrt(static_cast<double>(far)));
  // seeded from the spec seed: the same seed gives the same pixels, another seed other pixels
  EXPECT_EQ(renderClean(spec, 0).depth_m, view.depth_m);
  const CleanView reseeded = renderClean(parse(materialSpec("opaque", "{type: specular}", 6)), 0);
  EXPECT_EQ(spec.objects[2].material.specular_share, 0.3);
  long long same = 0;
  for (std::size_t i : far_pixels) same += reseeded.depth_m[i] != opaque.depth_m[i];
  EXPECT_LT(same, far / 2);  // about 30 % of them by chance
}

TEST(RenderMaterial, ExplicitOpaqueRendersByteIdentically) {
  // `material: opaque` on every object is the default: the same files, ground truth included
  const std::string text = readBytes(kSmallSpec);
  std::string edited;
  std::size_t pos = 0, count = 0;
  for (std::size_t next; (next = text.find("shape: ", pos)) != std::string::npos; pos = next + 7, ++count)
    edited += text.substr(pos, next - pos) + "material: opaque, shape: ";
  edited += text.substr(pos);
  ASSERT_EQ(count, 4u);
  TempDir tmp;
  const std::string spec_dir = std::string(TANGENT_SOURCE_DIR) + "/data/scenes/";
  auto explicit_spec = parseRenderSpec(edited, spec_dir + "tabletop_small.render.yaml");
  ASSERT_TRUE(explicit_spec) << explicit_spec.message();
  for (const auto& o : explicit_spec->objects) EXPECT_EQ(o.material.type, Material::kOpaque);
  ASSERT_TRUE(renderScene(*explicit_spec, tmp / "explicit", MaskLayout::kPalette, false));
  ASSERT_TRUE(renderScene(smallSpec(), tmp / "default", MaskLayout::kPalette, false));
  expectSameFolders(tmp.path() / "explicit", tmp.path() / "default");
  EXPECT_EQ(readBytes(tmp.path() / "default/ground_truth.yaml").find("material"), std::string::npos);
}

TEST(RenderTruth, RoundTripsMaterials) {
  RenderSpec spec = parse(materialSpec("{type: transparent, rim: {cos_max: 0.25, probability: 0.4}, tint: 0.2}",
                                       "{type: specular, share: 0.15, behind: [0.2, 0.6]}"));
  TempDir tmp;
  ASSERT_TRUE(renderScene(spec, tmp / "a", MaskLayout::kPalette, false));
  auto truth = readGroundTruth(tmp / "a");
  ASSERT_TRUE(truth) << truth.message();
  for (const auto& o : spec.objects) EXPECT_TRUE(truth->findObject(o.id)->material == o.material) << o.name;
  EXPECT_EQ(truth->findObject(1)->material.rim_cos_max, 0.25);
  EXPECT_EQ(truth->findObject(1)->material.rim_probability, 0.4);
  EXPECT_EQ(truth->findObject(1)->material.tint, 0.2);
  EXPECT_EQ(truth->findObject(3)->material.specular_behind_min_m, 0.2);
  EXPECT_EQ(truth->findObject(3)->material.specular_behind_max_m, 0.6);
  EXPECT_EQ(truth->findObject(2)->material.type, Material::kOpaque);
  spec = parse(materialSpec("opaque", "{type: dark, returns: 0.05}"));
  ASSERT_TRUE(renderScene(spec, tmp / "b", MaskLayout::kPalette, false));
  truth = readGroundTruth(tmp / "b");
  ASSERT_TRUE(truth) << truth.message();
  EXPECT_EQ(truth->findObject(3)->material.type, Material::kDark);
  EXPECT_EQ(truth->findObject(3)->material.dark_returns, 0.05);
  // a ground truth written before materials existed reads every object as opaque
  auto old = readGroundTruth(std::string(TANGENT_SOURCE_DIR) + "/data/scenes/tabletop_3cam");
  ASSERT_TRUE(old) << old.message();
  for (const auto& o : old->objects) EXPECT_EQ(o.material.type, Material::kOpaque) << o.name;
}

TEST(RenderTruth, BundledGlassSceneHasItsMaterials) {
  const std::string dir = std::string(TANGENT_SOURCE_DIR) + "/data/scenes/tabletop_glass_4cam";
  auto truth = readGroundTruth(dir);
  ASSERT_TRUE(truth) << truth.message();
  ASSERT_EQ(truth->cameras.size(), 4u);
  int transparent = 0, dark = 0, opaque = 0;
  for (const auto& o : truth->objects) {
    transparent += o.material.type == Material::kTransparent;
    dark += o.material.type == Material::kDark;
    opaque += o.material.type == Material::kOpaque;
    int cameras = 0;
    for (const auto& c : truth->cameras) cameras += c.visible_pixels.at(o.id) > 1000;
    EXPECT_GE(cameras, 3) << o.name;
  }
  EXPECT_EQ(transparent, 2);
  EXPECT_EQ(dark, 1);
  EXPECT_GE(opaque, 3);
  // the written depth: nothing on the dark object, mostly the background through the glass
  const RenderObject* black = &*std::find_if(truth->objects.begin(), truth->objects.end(),
                                             [](const RenderObject& o) { return o.material.type == Material::kDark; });
  for (const auto& c : truth->cameras) {
    auto mask = readPng(dir + "/" + c.name + "/masks/000000.png");
    auto depth = readPng(dir + "/" + c.name + "/depth/000000.png");
    ASSERT_TRUE(mask && depth);
    long long in_mask = 0;
    for (std::size_t i = 0; i < mask->samples.size(); ++i) {
      if (mask->samples[i] != black->id) continue;
      ++in_mask;
      ASSERT_EQ(depth->samples[i], 0) << c.name;
    }
    EXPECT_EQ(in_mask, c.visible_pixels.at(black->id));
  }
}

// spec errors: file:line:column: key: message, one pinned case per kind of mistake
struct BadSpec {
  const char* name;
  const char* objects;  // replaces the objects block of a valid spec
  const char* expected;
};

const char* kValidHead = R"(format: tangent/render
version: 1
table: {height: 0.0, center: [0.5, 0.0], size: [0.6, 0.6]}
cameras:
  - {name: cam, width: 96, height: 72, K: [80, 0, 48, 0, 80, 36, 0, 0, 1], depth_scale: 0.001,
     look_at: {eye: [0.5, -0.6, 0.5], target: [0.5, 0.0, 0.0]}}
)";

class RenderSpecErrors : public ::testing::TestWithParam<BadSpec> {};

TEST_P(RenderSpecErrors, NameFileLineAndKey) {
  const BadSpec& bad = GetParam();
  auto spec = parseRenderSpec(std::string(kValidHead) + bad.objects, "dir/bad.yaml");
  ASSERT_FALSE(spec) << bad.name;
  EXPECT_NE(spec.message().find(bad.expected), std::string::npos) << spec.message();
}

INSTANTIATE_TEST_SUITE_P(
    All, RenderSpecErrors,
    ::testing::Values(
        BadSpec{"nan_radius", "objects:\n  - {id: 1, shape: sphere, radius: .nan, pose: {x: 0.5, y: 0}}\n",
                "dir/bad.yaml:8:36: objects[0].radius: must be a finite number"},
        BadSpec{"inf_pose", "objects:\n  - {id: 1, shape: sphere, radius: 0.1, pose: {x: .inf, y: 0}}\n",
                "dir/bad.yaml:8:51: objects[0].pose.x: must be a finite number"},
        BadSpec{"unknown_shape", "objects:\n  - {id: 1, shape: cone, radius: 0.1, pose: {x: 0.5, y: 0}}\n",
                "dir/bad.yaml:8:20: objects[0].shape: unknown shape 'cone'"},
        BadSpec{"typo", "objects:\n  - {id: 1, shape: sphere, raduis: 0.1, pose: {x: 0.5, y: 0}}\n",
                "dir/bad.yaml:8:28: objects[0].raduis: unknown key"},
        BadSpec{"missing_radius", "objects:\n  - {id: 1, shape: sphere, pose: {x: 0.5, y: 0}}\n",
                "dir/bad.yaml:8:5: objects[0].radius: missing required key"},
        BadSpec{"wrong_shape_key", "objects:\n  - {id: 1, shape: sphere, radius: 0.1, height: 2, pose: {x: 0.5, y: 0}}\n",
                "objects[0].height: not used by a sphere"},
        BadSpec{"off_table", "objects:\n  - {id: 1, shape: box, size: [0.1, 0.1, 0.1], pose: {x: 0.78, y: 0}}\n",
                "dir/bad.yaml:8:54: objects[0].pose: object 'obj_1' stands partly off the table"},
        BadSpec{"overlap",
                "objects:\n  - {id: 1, shape: sphere, radius: 0.05, pose: {x: 0.5, y: 0}}\n"
                "  - {id: 2, name: b, shape: box, size: [0.1, 0.1, 0.1], pose: {x: 0.55, y: 0.05}}\n",
                "dir/bad.yaml:9:5: objects[1]: object 'b' overlaps object 'obj_1'"},
        BadSpec{"duplicate_id",
                "objects:\n  - {id: 1, shape: sphere, radius: 0.05, pose: {x: 0.4, y: 0}}\n"
                "  - {id: 1, name: b, shape: sphere, radius: 0.05, pose: {x: 0.6, y: 0}}\n",
                "dir/bad.yaml:9:10: objects[1].id: duplicate object id 1"},
        BadSpec{"bad_role", "objects:\n  - {id: 1, role: enemy, shape: sphere, radius: 0.05, pose: {x: 0.5, y: 0}}\n",
                "objects[0].role: unknown role 'enemy'"},
        BadSpec{"missing_mesh", "objects:\n  - {id: 1, shape: mesh, mesh: nowhere.obj, pose: {x: 0.5, y: 0}}\n",
                "dir/bad.yaml:8:32: objects[0].mesh: cannot load mesh: dir/nowhere.obj"},
        BadSpec{"unknown_material",
                "objects:\n  - {id: 1, shape: sphere, radius: 0.05, material: glass, pose: {x: 0.5, y: 0}}\n",
                "dir/bad.yaml:8:52: objects[0].material: unknown material 'glass' (expected opaque, transparent, dark "
                "or specular)"},
        BadSpec{"material_key_of_another",
                "objects:\n  - {id: 1, shape: sphere, radius: 0.05, material: {type: dark, share: 0.3}, pose: {x: 0.5, y: 0}}\n",
                "dir/bad.yaml:8:65: objects[0].material.share: unknown key (expected one of: type, returns)"},
        BadSpec{"material_without_type",
                "objects:\n  - {id: 1, shape: sphere, radius: 0.05, material: {share: 0.3}, pose: {x: 0.5, y: 0}}\n",
                "dir/bad.yaml:8:52: objects[0].material.type: missing required key"},
        BadSpec{"rim_probability",
                "objects:\n  - {id: 1, shape: sphere, radius: 0.05, material: {type: transparent, rim: {probability: 1.5}}, "
                "pose: {x: 0.5, y: 0}}\n",
                "dir/bad.yaml:8:91: objects[0].material.rim.probability: must be in [0, 1]"},
        BadSpec{"specular_behind",
                "objects:\n  - {id: 1, shape: sphere, radius: 0.05, material: {type: specular, behind: [1.0, 0.5]}, "
                "pose: {x: 0.5, y: 0}}\n",
                "dir/bad.yaml:8:77: objects[0].material.behind: must be [min, max] with 0 < min <= max"},
        BadSpec{"probability",
                "objects: []\nnoise: {dropout: 1.5}\n", "dir/bad.yaml:8:18: noise.dropout: is a probability"},
        BadSpec{"noise_nan", "objects: []\nnoise: {depth_sigma: {a: .nan, b: 0}}\n",
                "dir/bad.yaml:8:26: noise.depth_sigma.a: must be a finite number"},
        BadSpec{"depth_range", "objects: []\nnoise: {depth_range: [2, 1]}\n", "noise.depth_range: must be [min, max]"},
        BadSpec{"big_rotation", "objects: []\nnoise: {extrinsic_error: {rotation_deg: 45}}\n",
                "noise.extrinsic_error.rotation_deg: an extrinsic error above 10 degrees"},
        BadSpec{"frames", "objects: []\nframes: 0\n", "dir/bad.yaml:8:9: frames: frame count must be between 1 and 1000"},
        BadSpec{"missing_objects", "seed: 1\n", "dir/bad.yaml:1:1: objects: missing required key"}),
    [](const ::testing::TestParamInfo<BadSpec>& param) { return std::string(param.param.name); });

TEST(RenderSpec, CameraErrors) {
  const std::string head = "format: tangent/render\nversion: 1\ntable: {height: 0.0, center: [0.5, 0.0], size: [0.6, 0.6]}\n";
  struct Case {
    const char* camera;
    const char* expected;
  };
  for (const Case& c : {
           Case{"{name: cam, width: 96, height: 72, K: [80, 0, 48, 0, 80, 36, 0, 0, 1], depth_scale: 0.001}",
                "bad.yaml:5:5: cameras[0].T_base_camera: missing required key (or give look_at"},
           Case{"{name: cam, width: 96, height: 72, K: [80, 0, 48, 0, .nan, 36, 0, 0, 1], depth_scale: 0.001, "
                "look_at: {eye: [0, 0, 1], target: [0, 0, 0], up: [1, 0, 0]}}",
                "bad.yaml:5:58: cameras[0].K[4]: must be a finite number"},
           Case{"{name: cam, width: 96, height: 72, K: [80, 0, 48, 0, 80, 36, 0, 0, 1], depth_scale: 0, "
                "look_at: {eye: [0, 0, 1], target: [0, 0, 0], up: [1, 0, 0]}}",
                "cameras[0].depth_scale"},
           Case{"{name: cam, width: 96, height: 72, K: [80, 0, 48, 0, 80, 36, 0, 0, 1], depth_scale: 0.001, "
                "look_at: {eye: [0, 0, 1], target: [0, 0, 0]}}",
                "cameras[0].look_at: up must not be parallel"},
           Case{"{name: a/b, width: 96, height: 72, K: [80, 0, 48, 0, 80, 36, 0, 0, 1], depth_scale: 0.001, "
                "look_at: {eye: [0, 0, 1], target: [0, 0, 0], up: [1, 0, 0]}}",
                "cameras[0].name: camera name 'a/b' must be a plain folder name"},
       }) {
    auto spec = parseRenderSpec(head + "cameras:\n  - " + c.camera + "\nobjects: []\n", "bad.yaml");
    ASSERT_FALSE(spec) << c.camera;
    EXPECT_NE(spec.message().find(c.expected), std::string::npos) << spec.message();
  }
}

TEST(RenderSpec, LookAtFollowsOpenCvAxes) {
  const RenderSpec spec = parse(kPlaneSpec);
  const Eigen::Isometry3d& T = spec.cameras[1].model.T_base_camera;
  const Eigen::Vector3d z = (Eigen::Vector3d(0.1, 0.1, 0.1) - Eigen::Vector3d(0.3, -0.2, 0.9)).normalized();
  EXPECT_TRUE(T.linear().col(2).isApprox(z, 1e-12));
  EXPECT_LT(T.linear().col(1).z(), 0);  // image y (down) points down in the world
  EXPECT_NEAR(T.linear().determinant(), 1, 1e-12);
  EXPECT_TRUE(T.translation().isApprox(Eigen::Vector3d(0.3, -0.2, 0.9)));
}

TEST(RenderPng, RoundTripsEveryKind) {
  TempDir tmp;
  PngImage gray16{3, 2, PngKind::kGray16, {0, 1, 256, 65535, 1000, 7}, {}};
  PngImage palette{3, 2, PngKind::kPalette8, {0, 1, 2, 255, 9, 0}, davisPalette()};
  PngImage rgb{2, 1, PngKind::kRgb8, {1, 2, 3, 250, 251, 252}, {}};
  for (const PngImage* image : {&gray16, &palette, &rgb}) {
    const std::string path = tmp / "x.png";
    ASSERT_TRUE(writePng(path, *image).empty());
    auto read = readPng(path);
    ASSERT_TRUE(read) << read.message();
    EXPECT_EQ(read->kind, image->kind);
    EXPECT_EQ(read->samples, image->samples);
    EXPECT_EQ(read->palette, image->palette);
  }
  EXPECT_EQ(davisPalette()[1], (std::array<std::uint8_t, 3>{128, 0, 0}));
  EXPECT_EQ(davisPalette()[2], (std::array<std::uint8_t, 3>{0, 128, 0}));
  EXPECT_FALSE(readPng(writeFile(tmp / "not.png", "hello")));
  PngImage wrong{3, 2, PngKind::kGray8, {1, 2, 3}, {}};
  EXPECT_FALSE(writePng(tmp / "y.png", wrong).empty());
}

}  // namespace
}  // namespace tangent::render
