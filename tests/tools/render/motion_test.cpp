// Moving scenes (tools/render/src/motion.cpp and its use by the spec reader, the renderer and the
// ground truth): the motion formulas, per-frame truth against them, masks where the true poses
// project, frame 0 equal to the static scene, determinism, and every malformed motion key.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "tangent/perception/scene_description.hpp"
#include "tangent/render/render.hpp"
#include "test_util.hpp"

namespace tangent::render {
namespace {

using test::expectSameFolders;
using test::readBytes;
using test::TempDir;

Eigen::Matrix3d rotZ(double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

// base-frame angular velocity of a rotation path, by central differences: (R(t+h) R(t-h)^T - I) / 2h
Eigen::Vector3d numericAngularVelocity(const ObjectMotion& m, const Eigen::Isometry3d& T0, double t_s) {
  const double h = 1e-6;
  const Eigen::Matrix3d dR = m.stateAt(T0, t_s + h).T_base_object.linear() *
                             m.stateAt(T0, t_s - h).T_base_object.linear().transpose();
  return Eigen::Vector3d(dR(2, 1) - dR(1, 2), dR(0, 2) - dR(2, 0), dR(1, 0) - dR(0, 1)) / (2 * 2 * h);
}

TEST(RenderMotion, ConstantVelocityFollowsTheFormula) {
  ObjectMotion m;
  m.velocity_mps = Eigen::Vector3d(-0.25, 0.05, 0.0);
  m.angular_velocity_radps = Eigen::Vector3d(0, 0, 1.5);
  const Eigen::Isometry3d T0 = Eigen::Translation3d(0.6, -0.1, 0.03) * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ());
  // t = 0 is the start pose bit for bit
  EXPECT_EQ(m.stateAt(T0, 0).T_base_object.matrix(), T0.matrix());
  for (double t : {0.1, 0.5, 1.3}) {
    const ObjectState s = m.stateAt(T0, t);
    EXPECT_TRUE(s.T_base_object.translation().isApprox(Eigen::Vector3d(0.6 - 0.25 * t, -0.1 + 0.05 * t, 0.03), 1e-15));
    EXPECT_TRUE(s.T_base_object.linear().isApprox(rotZ(0.2 + 1.5 * t), 1e-14)) << t;
    EXPECT_EQ(s.velocity_mps, m.velocity_mps);
    EXPECT_EQ(s.angular_velocity_radps, m.angular_velocity_radps);
  }
  // about a tilted axis through the object's origin: the origin does not move, the rate matches
  m.velocity_mps.setZero();
  m.angular_velocity_radps = Eigen::Vector3d(0.3, -0.8, 0.5);
  const ObjectState s = m.stateAt(T0, 0.7);
  EXPECT_TRUE(s.T_base_object.translation().isApprox(T0.translation(), 1e-15));
  EXPECT_TRUE(numericAngularVelocity(m, T0, 0.7).isApprox(m.angular_velocity_radps, 1e-6));
}

TEST(RenderMotion, KeyframesInterpolateLinearlyAndSlerp) {
  ObjectMotion m;
  auto pose = [](double x, double y, double yaw) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = rotZ(yaw);
    T.translation() = Eigen::Vector3d(x, y, 0.02);
    return T;
  };
  m.keyframes = {{0.0, pose(0.3, 0.0, 0.0)}, {1.0, pose(0.5, 0.0, 0.6)}, {1.5, pose(0.5, 0.1, 0.6)}};
  const Eigen::Isometry3d ignored = pose(9, 9, 0);  // keyframed: the start pose is the first keyframe
  // inside a segment: position linear, yaw about a fixed axis linear (slerp), velocities constant
  ObjectState s = m.stateAt(ignored, 0.25);
  EXPECT_TRUE(s.T_base_object.translation().isApprox(Eigen::Vector3d(0.35, 0.0, 0.02), 1e-15));
  EXPECT_TRUE(s.T_base_object.linear().isApprox(rotZ(0.15), 1e-14));
  EXPECT_TRUE(s.velocity_mps.isApprox(Eigen::Vector3d(0.2, 0, 0), 1e-14));
  EXPECT_TRUE(s.angular_velocity_radps.isApprox(Eigen::Vector3d(0, 0, 0.6), 1e-14));
  // at a keyframe: exactly its pose, the velocities of the segment it starts
  s = m.stateAt(ignored, 1.0);
  EXPECT_EQ(s.T_base_object.matrix(), m.keyframes[1].T_base_object.matrix());
  EXPECT_TRUE(s.velocity_mps.isApprox(Eigen::Vector3d(0, 0.2, 0), 1e-14));
  EXPECT_TRUE(s.angular_velocity_radps.norm() < 1e-15);
  s = m.stateAt(ignored, 1.25);
  EXPECT_TRUE(s.T_base_object.translation().isApprox(Eigen::Vector3d(0.5, 0.05, 0.02), 1e-15));
  // after the last keyframe: resting there
  s = m.stateAt(ignored, 2.0);
  EXPECT_EQ(s.T_base_object.matrix(), m.keyframes[2].T_base_object.matrix());
  EXPECT_EQ(s.velocity_mps, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.angular_velocity_radps, Eigen::Vector3d::Zero());
  // a general rotation between two keyframes: the reported angular velocity is the path's own
  m.keyframes = {{0.0, pose(0.3, 0.0, 0.0)}, {2.0, pose(0.4, 0.1, 0.0)}};
  m.keyframes[1].T_base_object.linear() =
      Eigen::AngleAxisd(1.1, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  for (double t : {0.3, 1.0, 1.7}) {
    s = m.stateAt(ignored, t);
    EXPECT_TRUE(numericAngularVelocity(m, ignored, t).isApprox(s.angular_velocity_radps, 1e-6)) << t;
    EXPECT_NEAR(s.angular_velocity_radps.norm(), 1.1 / 2.0, 1e-12);
  }
}

// a top-down camera and a side camera over a table; a sliding box, a spinning box, a keyframed
// ball that comes to rest at t = 0.2 (frames 2 and 3 are the same), a still can
const char* kMovingSpec = R"(format: tangent/render
version: 1
seed: 5
frames: 4
frame_rate: 10
table: {height: 0.0, center: [0.5, 0.0], size: [0.8, 0.8]}
cameras:
  - {name: down, width: 200, height: 150, K: [300, 0, 100, 0, 300, 75, 0, 0, 1], depth_scale: 0.001,
     look_at: {eye: [0.5, 0.0, 1.0], target: [0.5, 0.0, 0.0], up: [1, 0, 0]}}
  - {name: side, width: 96, height: 72, K: [80, 0, 48, 0, 80, 36, 0, 0, 1], depth_scale: 0.001,
     look_at: {eye: [0.5, -0.7, 0.5], target: [0.5, 0.0, 0.0]}}
objects:
  - {id: 1, name: slider, shape: box, size: [0.08, 0.06, 0.05], pose: {x: 0.6, y: -0.1}, motion: {velocity: [-0.25, 0, 0]}}
  - {id: 2, name: spinner, shape: box, size: [0.1, 0.04, 0.04], pose: {x: 0.45, y: 0.15, yaw: 0.2},
     motion: {angular_velocity: [0, 0, 1.5]}}
  - id: 3
    name: hopper
    shape: sphere
    radius: 0.03
    motion:
      keyframes:
        - {t: 0, pose: {x: 0.35, y: -0.15}}
        - {t: 0.2, pose: {x: 0.4, y: -0.2}}
  - {id: 4, name: still, shape: cylinder, radius: 0.03, height: 0.08, pose: {x: 0.7, y: 0.2}}
noise:
  depth_sigma: {a: 0.001, b: 0.002}
  dropout: 0.01
  edges: {threshold: 0.02, width_px: 1, flying_probability: 0.3, dropout: 0.2}
)";

RenderSpec movingSpec() {
  auto spec = parseRenderSpec(kMovingSpec, "moving.render.yaml");
  EXPECT_TRUE(spec) << spec.message();
  return spec ? std::move(spec).value() : RenderSpec{};
}

const TruthObjectState& stateOf(const TruthFrame& frame, long long id) {
  const TruthObjectState* o = frame.findObject(id);
  EXPECT_NE(o, nullptr) << "object " << id << " in frame " << frame.name;
  static const TruthObjectState none;
  return o ? *o : none;
}

TEST(RenderMotion, SpecReadsEveryKindOfMotion) {
  const RenderSpec spec = movingSpec();
  ASSERT_TRUE(spec.moving());
  ASSERT_EQ(spec.motions.size(), 3u);
  EXPECT_EQ(spec.motions.at(1).velocity_mps, Eigen::Vector3d(-0.25, 0, 0));
  EXPECT_EQ(spec.motions.at(2).angular_velocity_radps, Eigen::Vector3d(0, 0, 1.5));
  ASSERT_EQ(spec.motions.at(3).keyframes.size(), 2u);
  // keyframe poses stand on the table like `pose`; the first is the object's pose
  EXPECT_EQ(spec.motions.at(3).keyframes[1].T_base_object.translation(), Eigen::Vector3d(0.4, -0.2, 0.03));
  EXPECT_EQ(spec.objects[2].T_base_object.matrix(), spec.motions.at(3).keyframes[0].T_base_object.matrix());
  EXPECT_EQ(spec.objects[2].T_base_object.translation(), Eigen::Vector3d(0.35, -0.15, 0.03));
  EXPECT_EQ(spec.motions.count(4), 0u);
  EXPECT_EQ(spec.frameTime(3), 0.3);
}

TEST(RenderMotion, TruthFramesFollowTheFormulas) {
  TempDir tmp;
  const RenderSpec spec = movingSpec();
  auto summary = renderScene(spec, tmp / "scene", MaskLayout::kPalette, false);
  ASSERT_TRUE(summary) << summary.message();
  auto truth = readGroundTruth(tmp / "scene");
  ASSERT_TRUE(truth) << truth.message();
  ASSERT_EQ(truth->frames.size(), 4u);
  for (std::size_t f = 0; f < 4; ++f) {
    const TruthFrame& frame = truth->frames[f];
    const double t = static_cast<double>(f) / 10;
    EXPECT_EQ(frame.name, spec.frames[f]);
    EXPECT_EQ(frame.t_s, t);
    ASSERT_EQ(frame.objects.size(), 4u);
    // the slider: x0 + v t, unrotated
    const TruthObjectState& slider = stateOf(frame, 1);
    EXPECT_TRUE(slider.state.T_base_object.translation().isApprox(Eigen::Vector3d(0.6 - 0.25 * t, -0.1, 0.025), 1e-15));
    EXPECT_TRUE(slider.state.T_base_object.linear().isApprox(Eigen::Matrix3d::Identity(), 1e-15));
    EXPECT_EQ(slider.state.velocity_mps, Eigen::Vector3d(-0.25, 0, 0));
    EXPECT_TRUE(slider.box.center_m.isApprox(Eigen::Vector3d(0.6 - 0.25 * t, -0.1, 0.025), 1e-15));
    EXPECT_TRUE(slider.box.size_m.isApprox(Eigen::Vector3d(0.08, 0.06, 0.05), 1e-15));
    // the spinner: yaw0 + w t about its own (fixed) origin
    const TruthObjectState& spinner = stateOf(frame, 2);
    EXPECT_TRUE(spinner.state.T_base_object.translation().isApprox(Eigen::Vector3d(0.45, 0.15, 0.02), 1e-15));
    EXPECT_TRUE(spinner.state.T_base_object.linear().isApprox(rotZ(0.2 + 1.5 * t), 1e-14)) << f;
    EXPECT_EQ(spinner.state.angular_velocity_radps, Eigen::Vector3d(0, 0, 1.5));
    // the hopper: linear from (0.35, -0.15) to (0.4, -0.2) over 0.2 s, then resting
    const TruthObjectState& hopper = stateOf(frame, 3);
    const double a = std::min(t / 0.2, 1.0);
    EXPECT_TRUE(hopper.state.T_base_object.translation().isApprox(
        Eigen::Vector3d(0.35 + 0.05 * a, -0.15 - 0.05 * a, 0.03), 1e-15))
        << f;
    const Eigen::Vector3d hopper_velocity = t < 0.2 ? Eigen::Vector3d(0.25, -0.25, 0) : Eigen::Vector3d::Zero();
    EXPECT_TRUE((hopper.state.velocity_mps - hopper_velocity).norm() < 1e-12) << f;
    // the can stands still
    const TruthObjectState& still = stateOf(frame, 4);
    EXPECT_EQ(still.state.T_base_object.matrix(), spec.objects[3].T_base_object.matrix());
    EXPECT_EQ(still.state.velocity_mps, Eigen::Vector3d::Zero());
    // the pixel counts are the frame's masks
    for (const auto& o : frame.objects)
      for (std::size_t c = 0; c < spec.cameras.size(); ++c)
        EXPECT_EQ(o.visible_pixels.at(spec.cameras[c].model.name), summary->frame_visible_pixels[f][c].at(o.id));
  }
  // the top level is frame 0, as every reader of static scenes expects
  for (const auto& o : truth->objects)
    EXPECT_EQ(o.T_base_object.matrix(), stateOf(truth->frames[0], o.id).state.T_base_object.matrix()) << o.name;
  EXPECT_GT(truth->frames[3].findObject(1)->visible_pixels.at("down"), 500);
}

// centroid of the pixels of `id` in a palette mask whose clean depth is depth_m (one face)
Eigen::Vector2d faceCentroid(const PngImage& mask, const CleanView& view, long long id, double depth_m, long long* count) {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  *count = 0;
  for (int v = 0; v < mask.height; ++v)
    for (int u = 0; u < mask.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * mask.width + u;
      if (mask.samples[i] == id && std::abs(view.depth_m[i] - depth_m) < 1e-9) {
        sum += Eigen::Vector2d(u, v);
        ++*count;
      }
    }
  return *count ? Eigen::Vector2d(sum / static_cast<double>(*count)) : sum;
}

TEST(RenderMotion, MaskMovesWithTheProjectedTruePose) {
  TempDir tmp;
  const RenderSpec spec = movingSpec();
  ASSERT_TRUE(renderScene(spec, tmp / "scene", MaskLayout::kPalette, false));
  auto truth = readGroundTruth(tmp / "scene");
  ASSERT_TRUE(truth) << truth.message();
  // the slider's top face stays at one depth under the top-down camera, so its pixels shift by the
  // projected displacement of its centre (the side faces in view change as it passes below)
  const calib::CameraModel& down = spec.cameras[0].model;
  const Eigen::Isometry3d T_camera_base = down.T_base_camera.inverse();
  auto projectTop = [&](const TruthObjectState& o) {
    const Eigen::Vector3d top = o.box.center_m + o.box.R_base_box * Eigen::Vector3d(0, 0, o.box.size_m.z() / 2);
    return *down.project(T_camera_base * top);
  };
  const double top_depth_m = 1.0 - 0.05;
  Eigen::Vector2d c0 = Eigen::Vector2d::Zero(), p0 = Eigen::Vector2d::Zero();
  long long n0 = 0;
  for (std::size_t f = 0; f < 4; ++f) {
    auto mask = readPng(tmp / ("scene/down/masks/" + spec.frames[f] + ".png"));
    ASSERT_TRUE(mask);
    long long n = 0;
    const Eigen::Vector2d c = faceCentroid(*mask, renderClean(spec, 0, f), 1, top_depth_m, &n);
    const Eigen::Vector2d p = projectTop(stateOf(truth->frames[f], 1));
    if (f == 0) {
      c0 = c, p0 = p, n0 = n;
      EXPECT_GT(n0, 400);  // 0.08 m x 0.06 m at 0.95 m, f = 300 px: 25 x 19 px
      continue;
    }
    const Eigen::Vector2d expected = p - p0;
    EXPECT_GT(expected.norm(), 7.0 * static_cast<double>(f));  // ~7.9 px per frame: a real move
    // a rectangle's pixel centroid moves in half-pixel steps
    EXPECT_LT((c - c0 - expected).norm(), 0.6) << "frame " << f << ": moved " << (c - c0).transpose()
                                                << ", projected " << expected.transpose();
    EXPECT_NEAR(static_cast<double>(n), static_cast<double>(n0), 0.06 * n0);  // the same face, rim pixels aside
  }
}

TEST(RenderMotion, EveryMaskedPixelLiesOnTheObjectAtItsFramePose) {
  TempDir tmp;
  const RenderSpec spec = movingSpec();
  ASSERT_TRUE(renderScene(spec, tmp / "scene", MaskLayout::kPalette, false));
  auto truth = readGroundTruth(tmp / "scene");
  ASSERT_TRUE(truth) << truth.message();
  for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
    const calib::CameraModel& cam = spec.cameras[c].model;
    for (std::size_t f : {1u, 3u}) {
      const CleanView view = renderClean(spec, c, f);
      // the written mask is this frame's render
      auto mask = readPng(tmp / ("scene/" + cam.name + "/masks/" + spec.frames[f] + ".png"));
      ASSERT_TRUE(mask);
      ASSERT_TRUE(std::equal(view.ids.begin(), view.ids.end(), mask->samples.begin())) << cam.name << " " << f;
      long long spinner = 0;
      for (int v = 0; v < view.height; ++v) {
        for (int u = 0; u < view.width; ++u) {
          const std::size_t i = static_cast<std::size_t>(v) * view.width + u;
          if (view.ids[i] != 1 && view.ids[i] != 2) continue;
          // the box at the truth's pose of this frame (a box: on one of its faces)
          const TruthObjectState& o = stateOf(truth->frames[f], view.ids[i]);
          const Eigen::Vector3d size = truth->findObject(o.id)->size_m;
          const Eigen::Vector3d p = o.state.T_base_object.inverse() *
                                    (cam.T_base_camera * cam.unproject(Eigen::Vector2d(u, v), view.depth_m[i]));
          ASSERT_LT(std::abs((p.cwiseAbs() - size / 2).maxCoeff()), 1e-9) << cam.name << " frame " << f << " " << u << "," << v;
          spinner += view.ids[i] == 2;
        }
      }
      EXPECT_GT(spinner, 30) << cam.name;
    }
  }
}

TEST(RenderMotion, FrameZeroIsTheStaticSceneAndStaticTruthHasNoFrames) {
  TempDir tmp;
  const RenderSpec moving = movingSpec();
  RenderSpec still = moving;
  still.motions.clear();  // every object stays at its pose at t = 0
  ASSERT_TRUE(renderScene(moving, tmp / "moving", MaskLayout::kPalette, false));
  ASSERT_TRUE(renderScene(still, tmp / "still", MaskLayout::kPalette, false));
  for (const auto& cam : moving.cameras)
    for (const char* kind : {"depth", "rgb", "masks"}) {
      const std::string file = cam.model.name + "/" + kind + "/000000.png";
      EXPECT_TRUE(readBytes(tmp.path() / "moving" / file) == readBytes(tmp.path() / "still" / file)) << file;
      // while later frames of the moving scene differ from the still one's
      const std::string last = cam.model.name + "/" + kind + "/000003.png";
      EXPECT_FALSE(readBytes(tmp.path() / "moving" / last) == readBytes(tmp.path() / "still" / last)) << last;
    }
  // the moving truth is the static truth plus its frames list
  const std::string moving_truth = readBytes(tmp.path() / "moving/ground_truth.yaml");
  const std::string still_truth = readBytes(tmp.path() / "still/ground_truth.yaml");
  EXPECT_EQ(still_truth.find("frames:"), std::string::npos);
  EXPECT_EQ(moving_truth.substr(0, still_truth.size()), still_truth);
  EXPECT_NE(moving_truth.find("\nframes:\n", still_truth.size() - 1), std::string::npos);
  auto truth = readGroundTruth(tmp / "still");
  ASSERT_TRUE(truth) << truth.message();
  EXPECT_TRUE(truth->frames.empty());
  // a static spec's frames are all frame 0 (the noise alone changes)
  EXPECT_EQ(readBytes(tmp.path() / "still/down/masks/000000.png"), readBytes(tmp.path() / "still/down/masks/000003.png"));
}

TEST(RenderMotion, DeterministicAndEveryLayoutPerFrame) {
  TempDir tmp;
  const RenderSpec spec = movingSpec();
  ASSERT_TRUE(renderScene(spec, tmp / "a", MaskLayout::kSam2, false));
  ASSERT_TRUE(renderScene(spec, tmp / "b", MaskLayout::kSam2, false));
  expectSameFolders(tmp.path() / "a", tmp.path() / "b");
  // per-object masks follow the object: the slider's differ between frames, the can's do not
  EXPECT_NE(readBytes(tmp.path() / "a/down/masks/001/000000.png"), readBytes(tmp.path() / "a/down/masks/001/000003.png"));
  EXPECT_EQ(readBytes(tmp.path() / "a/down/masks/004/000000.png"), readBytes(tmp.path() / "a/down/masks/004/000003.png"));
  // the ball rests from frame 2 on: frames 2 and 3 have the same masks
  EXPECT_EQ(readBytes(tmp.path() / "a/side/masks/003/000002.png"), readBytes(tmp.path() / "a/side/masks/003/000003.png"));
  EXPECT_NE(readBytes(tmp.path() / "a/side/masks/003/000000.png"), readBytes(tmp.path() / "a/side/masks/003/000002.png"));
}

TEST(RenderMotion, TruthFrameErrorsNameFileLineAndKey) {
  TempDir tmp;
  ASSERT_TRUE(renderScene(movingSpec(), tmp / "scene", MaskLayout::kPalette, false));
  const std::string text = readBytes(tmp.path() / "scene/ground_truth.yaml");
  const std::size_t frames = text.find("\nframes:\n");
  ASSERT_NE(frames, std::string::npos);
  struct Case {
    std::string good, bad, expected_key, expected_message;
  };
  for (const Case& c : {Case{"      - id: 2\n", "      - id: 9\n", "frames[0].objects[1].id", "no object with id 9"},
                        Case{"        velocity: [-0.25, 0, 0]\n", "        velocity: [.nan, 0, 0]\n",
                             "frames[0].objects[0].velocity[0]", "must be a finite number"},
                        Case{"    t: 0.1\n", "    t: 0\n", "frames[1].t", "must be after the previous frame's t"}}) {
    std::string broken = text;
    const std::size_t at = broken.find(c.good, frames);
    ASSERT_NE(at, std::string::npos) << c.good;
    broken.replace(at, c.good.size(), c.bad);
    const int line = 1 + static_cast<int>(std::count(broken.begin(), broken.begin() + static_cast<long>(at), '\n'));
    auto truth = parseGroundTruth(broken, "truth.yaml");
    ASSERT_FALSE(truth) << c.bad;
    EXPECT_NE(truth.message().find("truth.yaml:" + std::to_string(line) + ":"), std::string::npos) << truth.message();
    EXPECT_NE(truth.message().find(": " + c.expected_key + ": " + c.expected_message), std::string::npos)
        << truth.message();
  }
}

// malformed motion: file:line:column: key: message, one pinned case per mistake
struct BadMotion {
  const char* name;
  const char* objects;  // after a valid head with frame_rate (objects: is line 9)
  const char* expected;
};

const char* kMotionHead = R"(format: tangent/render
version: 1
table: {height: 0.0, center: [0.5, 0.0], size: [0.6, 0.6]}
cameras:
  - {name: cam, width: 96, height: 72, K: [80, 0, 48, 0, 80, 36, 0, 0, 1], depth_scale: 0.001,
     look_at: {eye: [0.5, -0.6, 0.5], target: [0.5, 0.0, 0.0]}}
frame_rate: 10
frames: 20
)";

class RenderMotionErrors : public ::testing::TestWithParam<BadMotion> {};

TEST_P(RenderMotionErrors, NameFileLineAndKey) {
  const BadMotion& bad = GetParam();
  auto spec = parseRenderSpec(std::string(kMotionHead) + bad.objects, "dir/bad.yaml");
  ASSERT_FALSE(spec) << bad.name;
  EXPECT_NE(spec.message().find(bad.expected), std::string::npos) << spec.message();
}

INSTANTIATE_TEST_SUITE_P(
    All, RenderMotionErrors,
    ::testing::Values(
        BadMotion{"nan_velocity",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, pose: {x: 0.5, y: 0}, motion: {velocity: [.nan, 0, 0]}}\n",
                  "dir/bad.yaml:10:84: objects[0].motion.velocity[0]: must be a finite number"},
        BadMotion{"inf_angular_velocity",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, pose: {x: 0.5, y: 0},\n"
                  "     motion: {angular_velocity: [0, 0, .inf]}}\n",
                  "dir/bad.yaml:11:40: objects[0].motion.angular_velocity[2]: must be a finite number"},
        BadMotion{"short_velocity",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, pose: {x: 0.5, y: 0}, motion: {velocity: [0.1, 0]}}\n",
                  "dir/bad.yaml:10:83: objects[0].motion.velocity:"},
        BadMotion{"unknown_key",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, pose: {x: 0.5, y: 0}, motion: {speed: 0.2}}\n",
                  "dir/bad.yaml:10:73: objects[0].motion.speed: unknown key (expected one of: velocity, angular_velocity, "
                  "keyframes)"},
        BadMotion{"empty",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, pose: {x: 0.5, y: 0}, motion: {}}\n",
                  "dir/bad.yaml:10:72: objects[0].motion: needs velocity, angular_velocity or keyframes"},
        BadMotion{"not_a_map",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, pose: {x: 0.5, y: 0}, motion: 0.2}\n",
                  "dir/bad.yaml:10:72: objects[0].motion:"},
        BadMotion{"both_kinds",
                  "objects:\n  - id: 1\n    shape: sphere\n    radius: 0.05\n    motion:\n      velocity: [0.1, 0, 0]\n"
                  "      keyframes: [{t: 0, pose: {x: 0.5, y: 0}}]\n",
                  "dir/bad.yaml:15:18: objects[0].motion.keyframes: give either velocity/angular_velocity (constant "
                  "velocity) or keyframes, not both"},
        BadMotion{"no_keyframes",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, motion: {keyframes: []}}\n",
                  "dir/bad.yaml:10:62: objects[0].motion.keyframes: needs at least one keyframe"},
        BadMotion{"first_not_at_zero",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, motion: {keyframes: [{t: 0.5, pose: {x: 0.5, y: 0}}]}}\n",
                  "dir/bad.yaml:10:67: objects[0].motion.keyframes[0].t: the first keyframe must be at t: 0 (it is the "
                  "object's pose at the start), got 0.5"},
        BadMotion{"not_increasing",
                  "objects:\n  - id: 1\n    shape: sphere\n    radius: 0.05\n    motion:\n      keyframes:\n"
                  "        - {t: 0, pose: {x: 0.5, y: 0}}\n        - {t: 0.4, pose: {x: 0.4, y: 0}}\n"
                  "        - {t: 0.4, pose: {x: 0.3, y: 0}}\n",
                  "dir/bad.yaml:17:15: objects[0].motion.keyframes[2].t: must be after the previous keyframe's t: 0.4 "
                  "(strictly increasing)"},
        BadMotion{"nan_t",
                  "objects:\n  - id: 1\n    shape: sphere\n    radius: 0.05\n    motion:\n      keyframes:\n"
                  "        - {t: 0, pose: {x: 0.5, y: 0}}\n        - {t: .nan, pose: {x: 0.4, y: 0}}\n",
                  "dir/bad.yaml:16:15: objects[0].motion.keyframes[1].t: must be a finite number"},
        BadMotion{"missing_t",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, motion: {keyframes: [{pose: {x: 0.5, y: 0}}]}}\n",
                  "dir/bad.yaml:10:63: objects[0].motion.keyframes[0].t: missing required key"},
        BadMotion{"missing_pose",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, motion: {keyframes: [{t: 0}]}}\n",
                  "dir/bad.yaml:10:63: objects[0].motion.keyframes[0].pose: missing required key (or give T_base_object)"},
        BadMotion{"keyframe_key_typo",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, motion: {keyframes: [{t: 0, pos: {x: 0.5, y: 0}}]}}\n",
                  "dir/bad.yaml:10:70: objects[0].motion.keyframes[0].pos: unknown key (expected one of: t, pose, "
                  "T_base_object)"},
        BadMotion{"keyframe_off_table",
                  "objects:\n  - id: 1\n    shape: sphere\n    radius: 0.05\n    motion:\n      keyframes:\n"
                  "        - {t: 0, pose: {x: 0.5, y: 0}}\n        - {t: 1, pose: {x: 0.79, y: 0}}\n",
                  "dir/bad.yaml:16:24: objects[0].motion.keyframes[1].pose: object 'obj_1' stands partly off the table"},
        BadMotion{"keyframe_nan_pose",
                  "objects:\n  - {id: 1, shape: sphere, radius: 0.05, motion: {keyframes: [{t: 0, pose: {x: .nan, y: 0}}]}}\n",
                  "dir/bad.yaml:10:80: objects[0].motion.keyframes[0].pose.x: must be a finite number"},
        BadMotion{"pose_beside_keyframes",
                  "objects:\n  - id: 1\n    shape: sphere\n    radius: 0.05\n    pose: {x: 0.5, y: 0}\n    motion:\n"
                  "      keyframes: [{t: 0, pose: {x: 0.5, y: 0}}]\n",
                  "dir/bad.yaml:13:11: objects[0].pose: the pose at t = 0 is the first keyframe's "
                  "(motion.keyframes[0]); remove it here"},
        BadMotion{"collides_later",
                  "objects:\n  - {id: 1, name: a, shape: sphere, radius: 0.05, pose: {x: 0.3, y: 0},\n"
                  "     motion: {velocity: [0.2, 0, 0]}}\n"
                  "  - {id: 2, name: b, shape: box, size: [0.1, 0.1, 0.1], pose: {x: 0.6, y: 0}}\n",
                  "dir/bad.yaml:11:14: objects[0].motion: object 'a' overlaps object 'b' at t = 1.1 s (frame 000011)"},
        BadMotion{"both_move_into_each_other",
                  "objects:\n  - {id: 1, name: a, shape: sphere, radius: 0.05, pose: {x: 0.3, y: 0}, motion: {velocity: [0.1, 0, 0]}}\n"
                  "  - {id: 2, name: b, shape: sphere, radius: 0.05, pose: {x: 0.7, y: 0}, motion: {velocity: [-0.1, 0, 0]}}\n",
                  "dir/bad.yaml:10:81: objects[0].motion: object 'a' overlaps object 'b' at t = 1.6 s (frame 000016)"}),
    [](const ::testing::TestParamInfo<BadMotion>& param) { return std::string(param.param.name); });

TEST(RenderMotion, BundledMovingBoxSlidesTowardsTheBase) {
  const std::string dir = std::string(TANGENT_SOURCE_DIR) + "/data/scenes/moving_box";
  auto truth = readGroundTruth(dir);
  ASSERT_TRUE(truth) << truth.message();
  auto scene = perception::readSceneDescription(dir);
  ASSERT_TRUE(scene) << scene.message();
  ASSERT_EQ(truth->frames.size(), scene->frames.size());
  ASSERT_GE(truth->frames.size(), 10u);
  const TruthObjectState& start = stateOf(truth->frames.front(), 1);
  const TruthObjectState& end = stateOf(truth->frames.back(), 1);
  // towards the robot base (the origin), at 0.2-0.3 m/s, on the table the whole way
  const double speed_mps = -start.state.velocity_mps.x();
  EXPECT_GE(speed_mps, 0.2);
  EXPECT_LE(speed_mps, 0.3);
  EXPECT_LT(end.state.T_base_object.translation().norm(), start.state.T_base_object.translation().norm() - 0.25);
  for (std::size_t f = 0; f < truth->frames.size(); ++f) {
    const TruthFrame& frame = truth->frames[f];
    EXPECT_EQ(frame.name, scene->frames[f]);
    EXPECT_EQ(frame.t_s, scene->stamps_s[f][0]);  // the truth's times are the timestamps'
    const TruthObjectState& box = stateOf(frame, 1);
    EXPECT_NEAR(box.box.center_m.x(), start.box.center_m.x() - speed_mps * frame.t_s, 1e-12);
    EXPECT_LT(std::abs(box.box.center_m.x() - truth->table.center_m.x()) + box.box.size_m.x() / 2,
              truth->table.size_m.x() / 2);
    for (const auto& c : truth->cameras) EXPECT_GT(box.visible_pixels.at(c.name), 500) << c.name << " " << frame.name;
  }
}

TEST(RenderMotion, NeedsAFrameRate) {
  const std::string spec =
      "format: tangent/render\nversion: 1\ntable: {height: 0.0, center: [0.5, 0.0], size: [0.6, 0.6]}\ncameras:\n"
      "  - {name: cam, width: 8, height: 6, K: [8, 0, 4, 0, 8, 3, 0, 0, 1], depth_scale: 0.001,\n"
      "     look_at: {eye: [0.5, -0.6, 0.5], target: [0.5, 0.0, 0.0]}}\nframes: 3\nobjects:\n  - {id: 1, shape: sphere, radius: 0.05, pose: {x: 0.5, y: 0}, motion: {velocity: [0.1, 0, 0]}}\n";
  auto parsed = parseRenderSpec(spec, "bad.yaml");
  ASSERT_FALSE(parsed);
  EXPECT_NE(parsed.message().find("bad.yaml:9:72: objects[0].motion: a moving object needs frame_rate > 0 (frame f is "
                                  "at t = f / frame_rate)"),
            std::string::npos)
      << parsed.message();
  // the same object with a rate parses (so the rate was the only problem)
  auto fixed = parseRenderSpec(spec + "frame_rate: 15\n", "bad.yaml");
  ASSERT_TRUE(fixed) << fixed.message();
  EXPECT_EQ(fixed->frameTime(2), 2.0 / 15);
}

}  // namespace
}  // namespace tangent::render
