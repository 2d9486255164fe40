// live_perception.hpp on a rendered scene: one frame set to a snapshot whose boxes are the scene
// pipeline's, and the faults of a frame set (late and doubled cameras, a pose that jumps, frozen
// and reordered frames, a burst of invalid depth), each with its outcome and the snapshot left as
// it was.
#include "tangent/live/live_perception.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <sys/resource.h>

#include <cmath>
#include <cstdlib>
#include <map>

#include "tangent/perception/images.hpp"

namespace tangent::live {
namespace {

const std::string kScene = std::string(TANGENT_SOURCE_DIR) + "/data/scenes/tabletop_small";

struct Fixture {
  perception::SceneDescription scene = perception::readSceneDescription(kScene).value();
  std::vector<perception::View> views = perception::loadViews(scene).value();
  LiveOptions options = [] {
    LiveOptions o;
    o.tracker.capacity = 8;
    return o;
  }();
  LivePerception live = LivePerception::create(scene, options).value();

  FrameSet frameSet(long long sequence, double stamp_s) const {
    FrameSet f;
    f.sequence = sequence;
    for (const auto& v : views) f.cameras.push_back({v, stamp_s, std::nullopt});
    return f;
  }
};

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

long minorFaults() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_minflt;
}

// After retainFreedMemory, a large block freed and allocated again comes back with its pages: no
// page faults (glibc's defaults hand it back to the kernel at free(), and touching the next one
// faults each of its 16384 pages in again).
TEST(RetainFreedMemory, ALargeBlockComesBackWithoutPageFaults) {
  if (!retainFreedMemory()) {
    EXPECT_TRUE(kSanitized) << "glibc's mallopt refused";
    return;
  }
  constexpr std::size_t kBytes = 64u << 20;
  // a write to every page, through volatile: stores to a block that is freed next are dead, and
  // the compiler may drop a memset
  const auto touch = [](char* block) {
    for (std::size_t i = 0; i < kBytes; i += 4096) static_cast<volatile char*>(block)[i] = 1;
  };
  char* first = static_cast<char*>(std::malloc(kBytes));
  ASSERT_NE(first, nullptr);
  const long at_start = minorFaults();
  touch(first);
  const long first_faults = minorFaults() - at_start;
  std::free(first);
  const long before = minorFaults();
  char* second = static_cast<char*>(std::malloc(kBytes));
  ASSERT_NE(second, nullptr);
  touch(second);
  const long faults = minorFaults() - before;
  std::free(second);
  // (in 4 KiB pages, or 2 MiB ones where transparent huge pages are always on)
  EXPECT_GE(first_faults, 32) << "a new block's pages fault in: the measurement works";
  EXPECT_LT(10 * faults, first_faults) << "the block's pages came back with it";
}

int active(const constraints::ConstraintSnapshot& s) {
  int n = 0;
  for (const auto& b : s.boxes) n += b.active;
  return n;
}

TEST(LivePerception, AFrameSetBecomesASnapshotOfThePipelinesBoxes) {
  Fixture s;
  constraints::ConstraintSnapshot snap(8);
  const FrameOutcome out = s.live.process(s.frameSet(0, 5.0), &snap);
  ASSERT_EQ(out.kind, FrameOutcome::Kind::kPublished) << out.error;
  EXPECT_EQ(snap.capture_time_s, 5.0);
  EXPECT_EQ(snap.sequence, 0);
  // the offline pipeline on the same views: the same obstacles, the same boxes
  const auto offline = perception::runScenePipeline(s.scene, s.views, s.options.pipeline).value();
  ASSERT_EQ(active(snap), static_cast<int>(offline.constraints.boxes.size()));
  for (const auto& box : offline.constraints.boxes) {
    const constraints::LiveBox* live = nullptr;
    for (const auto& b : snap.boxes)
      if (b.active && b.id == box.id) live = &b;
    ASSERT_NE(live, nullptr) << box.name;
    EXPECT_LT((live->center_m - box.center_m).norm(), 1e-9) << box.name;
    EXPECT_NEAR(live->size_m.prod(), box.size_m.prod(), 1e-12) << box.name;
  }
  ASSERT_TRUE(s.live.staticConstraints());
  EXPECT_EQ(s.live.staticConstraints()->planes.size(), 1u);
  EXPECT_TRUE(s.live.staticConstraints()->boxes.empty());
}

// The bundled moving scene through live perception frame by frame, as tangent live --replay
// feeds it: the sliding box and the standing can each keep one slot, their axes keep their order
// and direction and their sizes hold from set to set (no flip, no jitter beyond millimetres), and
// the tracked velocities converge on the truth: 0.3 m/s towards the robot, and rest.
TEST(LivePerception, ObjectsThroughTheSequenceKeepTheirSlotsAxesAndSizes) {
  const auto scene = perception::readSceneDescription(std::string(TANGENT_SOURCE_DIR) + "/data/scenes/moving_box").value();
  ASSERT_EQ(scene.stamps_s.size(), scene.frames.size());
  auto views = perception::loadViews(scene).value();
  LiveOptions options;
  options.tracker.capacity = 4;
  LivePerception live = LivePerception::create(scene, options).value();
  constraints::ConstraintSnapshot snap(4), previous(4);
  const struct {
    long long id;
    Eigen::Vector3d velocity_mps;
  } objects[] = {{1, Eigen::Vector3d(-0.3, 0, 0)}, {3, Eigen::Vector3d::Zero()}};  // box, can
  std::map<long long, std::size_t> slots;
  for (std::size_t f = 0; f < scene.frames.size(); ++f) {
    FrameSet set;
    set.sequence = static_cast<long long>(f);
    for (const auto& v : views)
      if (v.frame == scene.frames[f]) set.cameras.push_back({v, scene.stamps_s[f][v.camera_index], std::nullopt});
    ASSERT_EQ(set.cameras.size(), scene.cameras.size());
    const FrameOutcome out = live.process(std::move(set), &snap);
    ASSERT_EQ(out.kind, FrameOutcome::Kind::kPublished) << f << ": " << out.error;
    ASSERT_EQ(active(snap), 2) << f;
    for (const auto& object : objects) {
      std::size_t slot = snap.boxes.size();
      for (std::size_t s = 0; s < snap.boxes.size(); ++s)
        if (snap.boxes[s].active && snap.boxes[s].id == object.id) slot = s;
      ASSERT_LT(slot, snap.boxes.size()) << "frame " << f << ": object " << object.id;
      if (!slots.count(object.id)) slots[object.id] = slot;
      ASSERT_EQ(slot, slots[object.id]) << "frame " << f << ": object " << object.id << " keeps its slot";
      const constraints::LiveBox& box = snap.boxes[slot];
      if (f > 0) {
        const constraints::LiveBox& before = previous.boxes[slot];
        // no flip (a renamed or reversed axis turns the box by 90 or 180 degrees), and no
        // jitter: within 3 degrees. Every turn of the can's box about its axis fits the can
        // alike; without the previous orientation as a hint (PipelineOptions::orientation_keep)
        // it followed the noise, 12 degrees when the box passed in front of it
        const double turned = Eigen::AngleAxisd(before.R_base_box.transpose() * box.R_base_box).angle();
        EXPECT_LT(turned, 0.05) << "frame " << f << ", object " << object.id << " (rad)";
        const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
        double up_before = 0, up_now = 0;
        int axis_before = 0, axis_now = 0;
        for (int a = 0; a < 3; ++a) {
          if (std::abs(before.R_base_box.col(a).dot(up)) > up_before) up_before = std::abs(before.R_base_box.col(a).dot(up)), axis_before = a;
          if (std::abs(box.R_base_box.col(a).dot(up)) > up_now) up_now = std::abs(box.R_base_box.col(a).dot(up)), axis_now = a;
        }
        EXPECT_EQ(axis_now, axis_before) << "frame " << f << ", object " << object.id << ": the vertical axis keeps its place";
        EXPECT_GT(box.R_base_box.col(axis_now).dot(before.R_base_box.col(axis_before)), 0.99) << "and its direction";
        EXPECT_LT((box.size_m - before.size_m).cwiseAbs().maxCoeff(), 0.005) << "frame " << f << ", object " << object.id;
        // the box moves 2 cm a frame (0.3 m/s at 15 Hz)
        EXPECT_LT((box.center_m - before.center_m).norm(), 0.04) << "frame " << f << ", object " << object.id;
      }
      if (f >= 4) {
        EXPECT_LT((box.velocity_mps - object.velocity_mps).norm(), 0.05) << "frame " << f << ", object " << object.id;
      }
    }
    previous = snap;
  }
}

TEST(LivePerception, FrozenAndReorderedFramesAreRefusedAndChangeNothing) {
  Fixture s;
  constraints::ConstraintSnapshot snap(8);
  ASSERT_EQ(s.live.process(s.frameSet(0, 1.0), &snap).kind, FrameOutcome::Kind::kPublished);
  const auto before = snap;
  EXPECT_EQ(s.live.process(s.frameSet(1, 1.0), &snap).kind, FrameOutcome::Kind::kOutOfOrder) << "frozen";
  EXPECT_EQ(s.live.process(s.frameSet(2, 0.9), &snap).kind, FrameOutcome::Kind::kOutOfOrder) << "older";
  EXPECT_EQ(snap.sequence, before.sequence);
  EXPECT_EQ(snap.capture_time_s, before.capture_time_s);
  EXPECT_EQ(s.live.process(s.frameSet(3, 1.1), &snap).kind, FrameOutcome::Kind::kPublished);
}

TEST(LivePerception, ALateOrDoubledCameraIsDroppedNotWaitedFor) {
  Fixture s;
  constraints::ConstraintSnapshot snap(8);
  FrameSet f = s.frameSet(0, 2.0);
  f.cameras[1].stamp_s = 2.0 - 0.05;  // 50 ms behind the other camera
  f.cameras.push_back(f.cameras[0]);  // and the first one twice
  const FrameOutcome out = s.live.process(f, &snap);
  EXPECT_EQ(out.kind, FrameOutcome::Kind::kPublished) << out.error;
  ASSERT_EQ(out.dropped.size(), 2u);
  EXPECT_EQ(out.dropped[0], "right: 50 ms late");
  EXPECT_EQ(out.dropped[1], "left: sent twice");
  EXPECT_EQ(out.capture_time_s, 2.0) << "the set's time is that of the cameras kept";
  FrameSet none = s.frameSet(1, 3.0);
  for (auto& c : none.cameras) c.stamp_s = std::nan("");
  EXPECT_EQ(s.live.process(none, &snap).kind, FrameOutcome::Kind::kNoCameras);
}

TEST(LivePerception, AWristCameraWhosePoseJumpsIsDroppedForOneSet) {
  Fixture s;
  constraints::ConstraintSnapshot snap(8);
  const Eigen::Isometry3d T = s.scene.cameras[0].model.T_base_camera;
  FrameSet f = s.frameSet(0, 1.0);
  f.cameras[0].T_base_camera = T;
  ASSERT_EQ(s.live.process(f, &snap).kind, FrameOutcome::Kind::kPublished);
  Eigen::Isometry3d jumped = T;
  jumped.translation().x() += 0.3;
  f = s.frameSet(1, 1.1);
  f.cameras[0].T_base_camera = jumped;
  FrameOutcome out = s.live.process(f, &snap);
  EXPECT_EQ(out.kind, FrameOutcome::Kind::kPublished) << "the other camera still sees";
  ASSERT_EQ(out.dropped.size(), 1u);
  EXPECT_EQ(out.dropped[0].rfind("left: pose jumped 0.300 m", 0), 0u) << out.dropped[0];
  // the next set at the new pose is consistent with it again
  f = s.frameSet(2, 1.2);
  f.cameras[0].T_base_camera = jumped;
  out = s.live.process(f, &snap);
  EXPECT_TRUE(out.dropped.empty());
  f = s.frameSet(3, 1.3);
  f.cameras[0].T_base_camera = T;
  f.cameras[0].T_base_camera->matrix()(0, 0) = std::nan("");
  out = s.live.process(f, &snap);
  ASSERT_EQ(out.dropped.size(), 1u);
  EXPECT_EQ(out.dropped[0], "left: pose not finite");
}

TEST(LivePerception, ABurstOfInvalidDepthLeavesTheLastSnapshotInPlace) {
  Fixture s;
  constraints::ConstraintSnapshot snap(8);
  ASSERT_EQ(s.live.process(s.frameSet(0, 1.0), &snap).kind, FrameOutcome::Kind::kPublished);
  const auto before = snap;
  FrameSet zero = s.frameSet(1, 1.1);
  for (auto& c : zero.cameras) std::fill(c.view.depth.depth_m.begin(), c.view.depth.depth_m.end(), 0.0f);
  const FrameOutcome out = s.live.process(zero, &snap);
  // masks without any depth: the objects are bounded by their visual hulls against the table found
  // before, or, if nothing is usable, nothing is published; never a snapshot without the obstacles
  if (out.kind == FrameOutcome::Kind::kPublished) {
    EXPECT_EQ(active(snap), active(before));
  } else {
    EXPECT_EQ(out.kind, FrameOutcome::Kind::kPipelineFailed);
    EXPECT_FALSE(out.error.empty());
    EXPECT_EQ(snap.sequence, before.sequence);
  }
}

}  // namespace
}  // namespace tangent::live
