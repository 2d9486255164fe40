#include "tangent/constraints/atacom_filter.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "../common/scenarios.hpp"

namespace tangent::constraints {
namespace {

using namespace tangent::testing;

struct Pick {
  Robot robot = loadBundled("fr3");
  std::mt19937 rng{7};
  ConstraintSet scene = tableWithBoxes(rng, 2);
  AtacomFilter filter = make();
  AtacomFilter make() {
    RowSetOptions o;
    o.scene_links = *robot.config.scene_links;
    return AtacomFilter(RowSet::build(robot.model, robot.cover, scene, o).value(), pickPreset(robot.model));
  }
};

TEST(AtacomFilter, NanAnywhereGivesZeroAndInvalid) {
  Pick s;
  const int n = s.filter.dof();
  Eigen::VectorXd q(n), dq(n), out(n);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  dq.setConstant(0.1);
  for (int which = 0; which < 2 * n + 3; ++which) {
    Eigen::VectorXd qq = q, aa = dq;
    double now = 1, ta = 1, ts = 1;
    if (which < n) qq[which] = std::nan("");
    else if (which < 2 * n) aa[which - n] = INFINITY;
    else if (which == 2 * n) now = std::nan("");
    else if (which == 2 * n + 1) ta = -INFINITY;
    else ts = std::nan("");
    out.setConstant(42);
    const auto r = s.filter.step(qq, aa, now, ta, ts, out);
    EXPECT_EQ(r.status, FilterStatus::kInvalid) << which;
    EXPECT_EQ(out, Eigen::VectorXd::Zero(n)) << which;
  }
  // wrong sizes are invalid too
  Eigen::VectorXd short_q(3), out2(n);
  EXPECT_EQ(s.filter.step(short_q, dq, out2).status, FilterStatus::kInvalid);
}

TEST(AtacomFilter, StaleInputBrakesWithinTheDecelerationLimit) {
  Pick s;
  const int n = s.filter.dof();
  Eigen::VectorXd q(n), dq(n), out(n), previous(n);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  dq.setConstant(0.5);
  ASSERT_NE(s.filter.step(q, dq, 0, 0, 0, previous).status, FilterStatus::kInvalid);
  const double dt = s.filter.config().dt_s;
  for (int i = 1; i < 200; ++i) {
    const auto r = s.filter.step(q, dq, i * dt, 0, i * dt, out);  // the action stops coming
    if (i * dt > s.filter.config().stale_after_s) {
      EXPECT_EQ(r.status, FilterStatus::kStale);
      if (r.scale == 1) {
        EXPECT_LE((out - previous).cwiseAbs().maxCoeff(), 10 * dt + 1e-12);  // a_max = 10 rad/s^2
      }
      EXPECT_LE(out.cwiseAbs().maxCoeff(), previous.cwiseAbs().maxCoeff() + 1e-12);
    }
    previous = out;
  }
  EXPECT_LT(out.norm(), 1e-9) << "stopped";
}

TEST(AtacomFilter, FarFromBoundariesTheActionPassesAlmostUnchanged) {
  Pick s;
  const int n = s.filter.dof();
  Eigen::VectorXd q(n), dq(n), out(n);
  q << 0, -0.3, 0, -2.2, 0, 2.0, 0.8;
  dq << 0.05, -0.05, 0.05, 0.05, -0.05, 0.05, 0.05;
  const auto r = s.filter.step(q, dq, out);
  ASSERT_LT(r.k_max, -0.05);
  EXPECT_EQ(r.status, FilterStatus::kOk);
  EXPECT_LT((out - dq).norm() / dq.norm(), 0.05);
}

TEST(AtacomFilter, StatusNamesTheTouchingRows) {
  Pick s;
  const int n = s.filter.dof();
  const auto& limits = s.robot.model.limits();
  // from the pose far from every boundary, joints 4 (stretched) and 5 sit exactly on their limits
  // (k = 0) and joint 7 just inside the tolerance band
  Eigen::VectorXd q(n), dq = Eigen::VectorXd::Constant(n, 0.1), out(n);
  q << 0, -0.3, 0, limits[3].upper, limits[4].lower, 2.0, 0;
  const RowSet& rows = s.filter.rowSet();
  {
    const double tau = s.filter.config().atacom.tau;  // Pick builds its rows without a joint margin
    const double half = (limits[6].upper - limits[6].lower) / 2, mid = (limits[6].upper + limits[6].lower) / 2;
    q[6] = mid + half * std::sqrt(1 - tau / 2);  // k = ((q - mid)/half)^2 - 1 = -τ/2
  }
  const FilterStep r = s.filter.step(q, dq, out);
  const Eigen::VectorXd& k = s.filter.k();
  std::vector<int> expected;
  for (int i = 0; i < s.filter.rows(); ++i)
    if (k[i] > -s.filter.config().atacom.tau) expected.push_back(i);
  std::string names;
  for (int i : expected) names += rows.describe(i) + " (" + std::to_string(k[i]) + "); ";
  ASSERT_EQ(expected.size(), 3u) << "three joint-limit rows touch, not " << names;
  EXPECT_EQ(s.filter.touchingRows(), expected);
  EXPECT_EQ(r.touching, 3);
  ASSERT_EQ(r.touching_rows.count, 3);
  for (int j = 0; j < 3; ++j) {
    EXPECT_EQ(r.touching_rows.k[j], k[r.touching_rows.row[j]]);
    if (j) {
      EXPECT_GE(r.touching_rows.k[j - 1], r.touching_rows.k[j]) << "largest k first";
    }
    EXPECT_EQ(rows.info()[static_cast<std::size_t>(r.touching_rows.row[j])].type, RowType::kJointLimit);
  }
  EXPECT_EQ(r.touching_rows.row[0], r.k_max_row);
  EXPECT_EQ(rows.describe(r.touching_rows.row[2]), "joint_limit fr3_joint7");
  // nothing touches far inside
  q << 0, -0.3, 0, -2.2, 0, 2.0, 0.8;
  const FilterStep free = s.filter.step(q, dq, out);
  EXPECT_EQ(free.touching, 0);
  EXPECT_EQ(free.touching_rows.count, 0);
  EXPECT_TRUE(s.filter.touchingRows().empty());
}

TEST(AtacomFilter, MoreTouchingRowsThanTheStatusHoldsKeepsTheClosest) {
  // a table plane above the arm: every scene sphere violates it
  Robot robot = loadBundled("fr3");
  ConstraintSet scene;
  scene.planes.push_back({"ceiling_as_floor", Eigen::Vector3d::UnitZ(), 2.0});
  RowSetOptions o;
  o.scene_links = *robot.config.scene_links;
  AtacomFilter filter(RowSet::build(robot.model, robot.cover, scene, o).value(), pickPreset(robot.model));
  Eigen::VectorXd q(7), dq = Eigen::VectorXd::Zero(7), out(7);
  q << 0, -0.3, 0, -2.2, 0, 2.0, 0.8;
  const FilterStep r = filter.step(q, dq, out);
  int planes = 0;
  for (const auto& info : filter.rowSet().info()) planes += info.type == RowType::kPlane;
  ASSERT_GT(planes, TouchingRows::kCapacity);
  EXPECT_EQ(r.touching, planes);
  EXPECT_EQ(static_cast<int>(filter.touchingRows().size()), planes);
  ASSERT_EQ(r.touching_rows.count, TouchingRows::kCapacity);
  std::vector<double> all;
  for (int i : filter.touchingRows()) all.push_back(filter.k()[i]);
  std::sort(all.rbegin(), all.rend());
  for (int j = 0; j < TouchingRows::kCapacity; ++j) {
    EXPECT_EQ(r.touching_rows.k[j], all[static_cast<std::size_t>(j)]) << j;
    const auto& info = filter.rowSet().info()[static_cast<std::size_t>(r.touching_rows.row[j])];
    EXPECT_EQ(info.type, RowType::kPlane);
    EXPECT_EQ(info.object, "ceiling_as_floor");
  }
  EXPECT_EQ(r.status, FilterStatus::kInfeasible);
  const std::string name = filter.rowSet().describe(r.touching_rows.row[0]);
  EXPECT_EQ(name.rfind("plane ceiling_as_floor: fr3_", 0), 0u) << name;
  EXPECT_NE(name.find(" sphere "), std::string::npos) << name;
}

TEST(AtacomFilter, RejectZeroesAndRestartsTheBrakeRamp) {
  Pick s;
  Eigen::VectorXd q(7), dq = Eigen::VectorXd::Constant(7, 0.5), out(7);
  q << 0, -0.3, 0, -2.2, 0, 2.0, 0.8;
  s.filter.step(q, dq, 0, 0, 0, out);
  ASSERT_GT(out.norm(), 0.5);
  const FilterStep r = s.filter.reject(out);
  EXPECT_EQ(r.status, FilterStatus::kInvalid);
  EXPECT_EQ(out, Eigen::VectorXd::Zero(7));
  // the ramp now starts from rest: a stale step stays at (about) zero
  s.filter.step(q, dq, 1, 0, 1, out);
  EXPECT_LT(out.norm(), 1e-9);
}

}  // namespace
}  // namespace tangent::constraints
