// tracker.hpp: slots kept by id, axes that do not jump when the fitter permutes them, velocities
// from the recent frames, occluded objects held and grown, and the faults (out-of-order frames,
// more objects than slots).
#include "tangent/live/tracker.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>
#include <random>

namespace tangent::live {
namespace {

using constraints::Box;
using constraints::ConstraintSnapshot;
using constraints::LiveBox;

Box box(long long id, const Eigen::Vector3d& center, const Eigen::Matrix3d& R, const Eigen::Vector3d& size) {
  Box b;
  b.name = "object_" + std::to_string(id);
  b.id = id;
  b.center_m = center;
  b.R_base_box = R;
  b.size_m = size;
  return b;
}

Eigen::Matrix3d yaw(double rad) { return Eigen::AngleAxisd(rad, Eigen::Vector3d::UnitZ()).toRotationMatrix(); }

// the 24 signed permutation matrices with determinant +1
std::vector<Eigen::Matrix3d> boxSymmetries() {
  std::vector<Eigen::Matrix3d> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d P = Eigen::Matrix3d::Zero();
      for (int i = 0; i < 3; ++i) P(p[i], i) = (signs >> i) & 1 ? -1 : 1;
      if (P.determinant() > 0) out.push_back(P);
    }
  return out;
}

double angleBetween(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) { return Eigen::AngleAxisd(A.transpose() * B).angle(); }

TEST(AlignAxes, UndoesEverySymmetryOfTheBox) {
  const auto symmetries = boxSymmetries();
  ASSERT_EQ(symmetries.size(), 24u);
  std::mt19937 rng(11);
  std::normal_distribution<double> g(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Matrix3d R = Eigen::Quaterniond(g(rng), g(rng), g(rng), g(rng)).normalized().toRotationMatrix();
    const Eigen::Vector3d size(0.1 + 0.01 * trial, 0.2, 0.35);
    for (const auto& P : symmetries) {
      Eigen::Matrix3d Rp = R * P;  // the same box, its axes renamed
      Eigen::Vector3d sp = P.cwiseAbs().transpose() * size;
      alignAxes(R, &Rp, &sp);
      EXPECT_LT((Rp - R).cwiseAbs().maxCoeff(), 1e-12) << trial;
      EXPECT_LT((sp - size).cwiseAbs().maxCoeff(), 1e-15) << trial;
      EXPECT_GT(Rp.determinant(), 0);
    }
  }
}

TEST(BoxTracker, AnIdKeepsItsSlotAndAGoneObjectFreesIt) {
  TrackerOptions o;
  o.capacity = 3;
  o.forget_after_s = 0.2;
  BoxTracker tracker(o);
  ConstraintSnapshot snap;
  const Eigen::Vector3d s(0.1, 0.1, 0.1);
  auto u = tracker.update({box(5, {0.5, 0, 0.05}, yaw(0), s), box(9, {0.6, 0.2, 0.05}, yaw(0), s)}, 0.0, 0, &snap);
  EXPECT_EQ(u.started, 2);
  ASSERT_EQ(snap.boxes.size(), 3u);
  EXPECT_EQ(snap.boxes[0].id, 5);
  EXPECT_EQ(snap.boxes[1].id, 9);
  EXPECT_FALSE(snap.boxes[2].active);
  // the order of the boxes in a frame set does not move them between slots
  u = tracker.update({box(9, {0.6, 0.2, 0.05}, yaw(0), s), box(5, {0.5, 0, 0.05}, yaw(0), s)}, 0.1, 1, &snap);
  EXPECT_EQ(u.started, 0);
  EXPECT_EQ(snap.boxes[0].id, 5);
  EXPECT_EQ(snap.boxes[1].id, 9);
  // 5 leaves; held while it may be occluded, then its slot is off and a new object takes it
  u = tracker.update({box(9, {0.6, 0.2, 0.05}, yaw(0), s)}, 0.2, 2, &snap);
  EXPECT_EQ(u.held, 1);
  EXPECT_TRUE(snap.boxes[0].active);
  u = tracker.update({box(9, {0.6, 0.2, 0.05}, yaw(0), s)}, 0.35, 3, &snap);
  EXPECT_EQ(u.forgotten, 1);
  EXPECT_FALSE(snap.boxes[0].active);
  u = tracker.update({box(9, {0.6, 0.2, 0.05}, yaw(0), s), box(12, {0.4, -0.2, 0.05}, yaw(0), s)}, 0.4, 4, &snap);
  EXPECT_EQ(u.started, 1);
  EXPECT_EQ(snap.boxes[0].id, 12);
  EXPECT_EQ(snap.boxes[0].velocity_mps, Eigen::Vector3d::Zero()) << "a new track has no history";
  EXPECT_EQ(snap.sequence, 4);
  EXPECT_EQ(snap.capture_time_s, 0.4);
}

TEST(BoxTracker, VelocitiesOfASteadilyMovingAndTurningBox) {
  BoxTracker tracker(TrackerOptions{});
  ConstraintSnapshot snap;
  const Eigen::Vector3d c0(0.5, 0.3, 0.06), v(0.05, -0.3, 0.0);
  const double w = 0.8;  // rad/s about z
  for (int f = 0; f < 12; ++f) {
    const double t = f / 30.0;
    tracker.update({box(1, c0 + t * v, yaw(0.2 + w * t), Eigen::Vector3d(0.2, 0.1, 0.12))}, t, f, &snap);
  }
  EXPECT_LT((snap.boxes[0].velocity_mps - v).norm(), 1e-9);
  EXPECT_LT((snap.boxes[0].angular_velocity_radps - Eigen::Vector3d(0, 0, w)).norm(), 1e-9);
  // with the depth noise of a real camera on the centre (2 mm) the estimate stays within 3 cm/s
  BoxTracker noisy(TrackerOptions{});
  std::mt19937 rng(4);
  std::normal_distribution<double> n(0, 0.002);
  double worst = 0;
  for (int f = 0; f < 90; ++f) {
    const double t = f / 30.0;
    noisy.update({box(1, c0 + t * v + Eigen::Vector3d(n(rng), n(rng), n(rng)), yaw(0.2), Eigen::Vector3d(0.2, 0.1, 0.12))},
                 t, f, &snap);
    if (f >= 8) worst = std::max(worst, (snap.boxes[0].velocity_mps - v).norm());
  }
  EXPECT_LT(worst, 0.03);
  EXPECT_GT(worst, 0.0);
}

TEST(BoxTracker, AxesDoNotJumpWhenTheFitterRenamesThemOrNoiseTipsASquareBox) {
  const auto symmetries = boxSymmetries();
  BoxTracker tracker(TrackerOptions{});
  ConstraintSnapshot snap;
  std::mt19937 rng(8);
  std::uniform_int_distribution<std::size_t> pick(0, symmetries.size() - 1);
  std::normal_distribution<double> noise(0, 0.3 * M_PI / 180);
  const Eigen::Vector3d size(0.12, 0.12, 0.3);  // a square footprint: yaw 45 and -45 deg are the same box
  Eigen::Matrix3d previous;
  Eigen::Vector3d previous_size;
  for (int f = 0; f < 60; ++f) {
    // a fitter returns the box at 45 deg +- noise, with its axes in any order and direction
    const Eigen::Matrix3d truth = yaw(M_PI / 4 + noise(rng));
    const Eigen::Matrix3d& P = symmetries[pick(rng)];
    tracker.update({box(3, {0.5, 0, 0.15}, truth * P, P.cwiseAbs().transpose() * size)}, f / 30.0, f, &snap);
    const auto& out = snap.boxes[0];
    if (f > 0) {
      EXPECT_LT(angleBetween(previous, out.R_base_box), 3 * M_PI / 180) << "frame " << f;
      EXPECT_EQ(out.size_m, previous_size) << "frame " << f;
    }
    previous = out.R_base_box;
    previous_size = out.size_m;
  }
  EXPECT_LT(snap.boxes[0].angular_velocity_radps.norm(), 0.2) << "noise, not a spin";
}

TEST(BoxTracker, AnOccludedObjectIsHeldAndGrownByTheSpeedBound) {
  TrackerOptions o;
  o.object_speed_max_mps = 0.4;
  BoxTracker tracker(o);
  ConstraintSnapshot snap;
  const Eigen::Vector3d s(0.1, 0.2, 0.3);
  tracker.update({box(2, {0.5, 0, 0.15}, yaw(0.3), s), box(4, {0.7, 0, 0.15}, yaw(0), s)}, 1.0, 0, &snap);
  const auto u = tracker.update({box(4, {0.7, 0, 0.15}, yaw(0), s)}, 1.1, 1, &snap);
  EXPECT_EQ(u.held, 1);
  EXPECT_TRUE(snap.boxes[0].active);
  EXPECT_LT((snap.boxes[0].size_m - (s.array() + 2 * 0.4 * 0.1).matrix()).norm(), 1e-12);
  EXPECT_EQ(snap.boxes[0].center_m, Eigen::Vector3d(0.5, 0, 0.15));
  // seen again: its measured size, not the grown one
  tracker.update({box(2, {0.52, 0, 0.15}, yaw(0.3), s), box(4, {0.7, 0, 0.15}, yaw(0), s)}, 1.15, 2, &snap);
  EXPECT_LT((snap.boxes[0].size_m - s).norm(), 1e-15);
  // where they can be 0.25 s later (live perception's regions for the visual hull): each as last
  // seen, grown by the same bound
  std::vector<LiveBox> regions;
  tracker.reachable(1.4, &regions);
  ASSERT_EQ(regions.size(), 2u);
  for (const LiveBox& r : regions) EXPECT_LT((r.size_m - (s.array() + 2 * 0.4 * 0.25).matrix()).norm(), 1e-12);
  EXPECT_EQ(regions[0].center_m, Eigen::Vector3d(0.52, 0, 0.15));
}

TEST(BoxTracker, RefusesFramesOutOfOrderAndRepeated) {
  BoxTracker tracker(TrackerOptions{});
  ConstraintSnapshot snap;
  const Eigen::Vector3d s(0.1, 0.1, 0.1);
  ASSERT_TRUE(tracker.update({box(1, {0.5, 0, 0.05}, yaw(0), s)}, 2.0, 7, &snap).accepted);
  const ConstraintSnapshot before = snap;
  for (double t : {2.0, 1.9, std::nan(""), -std::numeric_limits<double>::infinity()}) {
    EXPECT_FALSE(tracker.update({box(1, {0.9, 0, 0.05}, yaw(0), s)}, t, 8, &snap).accepted) << t;
    EXPECT_EQ(snap.sequence, before.sequence);
    EXPECT_EQ(snap.boxes[0].center_m, before.boxes[0].center_m);
  }
}

TEST(BoxTracker, MoreObjectsThanSlotsAreCountedNotDropped) {
  TrackerOptions o;
  o.capacity = 2;
  BoxTracker tracker(o);
  ConstraintSnapshot snap;
  const Eigen::Vector3d s(0.1, 0.1, 0.1);
  const auto u = tracker.update(
      {box(1, {0.5, 0, 0.05}, yaw(0), s), box(2, {0.6, 0, 0.05}, yaw(0), s), box(3, {0.7, 0, 0.05}, yaw(0), s)}, 0, 0, &snap);
  EXPECT_EQ(u.seen, 2);
  EXPECT_EQ(u.overflow, 1);
  EXPECT_EQ(snap.boxes.size(), 2u);
  EXPECT_EQ(snap.untracked, 1) << "the snapshot says an obstacle is missing from it";
  // once one leaves, every obstacle has a slot again: the gone one's slot is freed by the update
  // that forgets it, and taken in the next
  const std::vector<constraints::Box> two = {box(1, {0.5, 0, 0.05}, yaw(0), s), box(3, {0.7, 0, 0.05}, yaw(0), s)};
  auto later = tracker.update(two, o.forget_after_s + 0.1, 1, &snap);
  EXPECT_EQ(later.forgotten, 1);
  later = tracker.update(two, o.forget_after_s + 0.2, 2, &snap);
  EXPECT_EQ(later.overflow, 0);
  EXPECT_EQ(later.started, 1);
  EXPECT_EQ(snap.untracked, 0);
}

TEST(BoxTracker, WithoutVelocityEstimationEveryVelocityIsZero) {
  TrackerOptions o;
  o.estimate_velocity = false;
  BoxTracker tracker(o);
  ConstraintSnapshot snap;
  for (int f = 0; f < 5; ++f)
    tracker.update({box(1, Eigen::Vector3d(0.5, 0.1 * f, 0.05), yaw(0.1 * f), Eigen::Vector3d(0.1, 0.1, 0.1))}, f * 0.1, f,
                   &snap);
  EXPECT_EQ(snap.boxes[0].velocity_mps, Eigen::Vector3d::Zero());
  EXPECT_EQ(snap.boxes[0].angular_velocity_radps, Eigen::Vector3d::Zero());
  EXPECT_EQ(snap.boxes[0].center_m, Eigen::Vector3d(0.5, 0.4, 0.05));
}

}  // namespace
}  // namespace tangent::live
