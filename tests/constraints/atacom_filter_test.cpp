#include "tangent/constraints/atacom_filter.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace tangent::constraints
