// snapshot.hpp: what makes a live box acceptable to the filter (check()), and that a snapshot is
// a fixed-capacity value: copying one into a slot of the same capacity keeps its storage.
#include "tangent/constraints/snapshot.hpp"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace tangent::constraints {
namespace {

LiveBox good() {
  LiveBox b;
  b.active = true;
  b.id = 4;
  b.center_m = Eigen::Vector3d(0.5, 0.1, 0.05);
  b.R_base_box = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  b.size_m = Eigen::Vector3d(0.1, 0.2, 0.0);  // a flat box is a box
  b.velocity_mps = Eigen::Vector3d(0.1, 0, 0);
  return b;
}

TEST(LiveBoxCheck, AcceptsABoxAndNamesEachProblem) {
  EXPECT_EQ(check(good()), SnapshotProblem::kOk);
  EXPECT_EQ(check(LiveBox{}), SnapshotProblem::kOk) << "an inactive slot";
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int field = 0; field < 5; ++field) {
    LiveBox b = good();
    if (field == 0) b.center_m.y() = nan;
    if (field == 1) b.R_base_box(2, 2) = nan;
    if (field == 2) b.size_m.z() = std::numeric_limits<double>::infinity();
    if (field == 3) b.velocity_mps.x() = nan;
    if (field == 4) b.angular_velocity_radps.z() = -std::numeric_limits<double>::infinity();
    EXPECT_EQ(check(b), SnapshotProblem::kNotFinite) << field;
    b.active = false;
    EXPECT_EQ(check(b), SnapshotProblem::kOk) << "inactive slots are never read: " << field;
  }
  LiveBox b = good();
  b.size_m.x() = -1e-9;
  EXPECT_EQ(check(b), SnapshotProblem::kNegativeSize);
  b = good();
  b.R_base_box.col(0) *= -1;  // a reflection: orthonormal, determinant -1
  EXPECT_EQ(check(b), SnapshotProblem::kNotARotation);
  b = good();
  b.R_base_box *= 1.001;  // a scaled rotation
  EXPECT_EQ(check(b), SnapshotProblem::kNotARotation);
  b = good();
  b.R_base_box(0, 0) += 5e-7;  // within the tolerance: what float round-off leaves
  EXPECT_EQ(check(b), SnapshotProblem::kOk);
  EXPECT_STREQ(toString(SnapshotProblem::kCapacity), "wrong box count");
  EXPECT_STREQ(toString(SnapshotProblem::kNotARotation), "not a rotation");
}

TEST(ConstraintSnapshot, CopiesKeepTheCapacityAndTheStorage) {
  ConstraintSnapshot a(8), b(8);
  EXPECT_EQ(a.boxes.size(), 8u);
  EXPECT_EQ(a.sequence, -1) << "nothing perceived yet";
  a.boxes[5] = good();
  a.capture_time_s = 3.5;
  const LiveBox* storage = b.boxes.data();
  b = a;
  EXPECT_EQ(b.boxes.data(), storage) << "same capacity: assigned in place";
  EXPECT_TRUE(b.boxes[5].active);
  EXPECT_EQ(b.capture_time_s, 3.5);
}

}  // namespace
}  // namespace tangent::constraints
