#include "tangent/constraints/atacom_filter.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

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
    return AtacomFilter::create(RowSet::build(robot.model, robot.cover, scene, o).value(), pickPreset(robot.model)).value();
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
    const auto r = s.filter.step(qq, aa, StepTimes{now, ta, ts}, out);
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
  ASSERT_NE(s.filter.step(q, dq, StepTimes{}, previous).status, FilterStatus::kInvalid);
  const double dt = s.filter.config().dt_s;
  for (int i = 1; i < 200; ++i) {
    const auto r = s.filter.step(q, dq, StepTimes{i * dt, 0, i * dt}, out);  // the action stops coming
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
  AtacomFilter filter = AtacomFilter::create(RowSet::build(robot.model, robot.cover, scene, o).value(), pickPreset(robot.model)).value();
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
  s.filter.step(q, dq, StepTimes{}, out);
  ASSERT_GT(out.norm(), 0.5);
  const FilterStep r = s.filter.reject(out);
  EXPECT_EQ(r.status, FilterStatus::kInvalid);
  EXPECT_EQ(out, Eigen::VectorXd::Zero(7));
  // the ramp now starts from rest: a stale step stays at (about) zero
  s.filter.step(q, dq, StepTimes{1, 0, 1}, out);
  EXPECT_LT(out.norm(), 1e-9);
}

// G (u_aux + B_q u_rfm) for the filter's own rows at q, from a separate AtacomCore: the unscaled
// safe velocity FilterStep::scale is measured against, computed without the filter's help
Eigen::VectorXd unscaledReference(const AtacomFilter& filter, const Eigen::VectorXd& q, const Eigen::VectorXd& dq_policy) {
  RowSet rows = filter.rowSet();  // a copy: evaluate() writes its buffers
  const int n = rows.dof(), m = rows.rows();
  const FilterConfig& c = filter.config();
  Eigen::VectorXd k(m), psi(m), beta(m), ua(n), ut(n);
  Eigen::MatrixXd J(m, n);
  rows.evaluate(q, k, J, psi);
  for (int i = 0; i < m; ++i) {
    const RowType t = rows.type(i);
    beta[i] = t == RowType::kJointLimit      ? c.beta_joint
              : t == RowType::kSelfCollision ? c.beta_self
              : t == RowType::kLinkPoint     ? c.beta_point
                                             : c.beta_scene;
  }
  AtacomCore core(n, m);
  core.solve(k, J, psi, c.v_max, beta, dq_policy.cwiseQuotient(c.v_max), c.atacom, ua, ut);
  return (ua + ut).cwiseProduct(c.v_max);
}

// the scale reported is the ratio applied: |dq_safe| / |G (u_aux + B_q u_rfm)|
void expectScaleIsTheAppliedRatio(const AtacomFilter& filter, const FilterStep& r, const Eigen::VectorXd& q,
                                  const Eigen::VectorXd& dq_policy, const Eigen::VectorXd& out) {
  const Eigen::VectorXd unscaled = unscaledReference(filter, q, dq_policy);
  EXPECT_LT((filter.unscaledVelocity() - unscaled).norm(), 1e-12 * unscaled.norm());
  EXPECT_NEAR(r.scale, out.norm() / unscaled.norm(), 1e-12);
}

TEST(AtacomFilter, ScaleIsTheRatioAppliedWhenSaturating) {
  Pick s;
  const int n = s.filter.dof();
  // far from every boundary (u_aux = 0), the wrist asked for 1.6 times its velocity limit
  Eigen::VectorXd q(n), dq = Eigen::VectorXd::Zero(n), out(n);
  q << 0, -0.3, 0, -2.2, 0, 2.0, 0.8;
  dq[6] = 1.6 * s.filter.config().v_max[6];
  const FilterStep r = s.filter.step(q, dq, out);
  ASSERT_LT(r.k_max, -0.05);
  EXPECT_EQ(r.status, FilterStatus::kScaled);
  EXPECT_NEAR(r.saturation_scale, 1 / 1.6, 0.02) << "the wrist at its limit";
  EXPECT_EQ(r.guard_scale, 1) << "the guard does not act here";
  EXPECT_NEAR(out.cwiseAbs().cwiseQuotient(s.filter.config().v_max).maxCoeff(), 1, 1e-12);
  expectScaleIsTheAppliedRatio(s.filter, r, q, dq, out);
  // with u_aux = 0 the tangential part is all of it: the ratio is saturate()'s factor (the old
  // `scale`, the guard's s alone, said 1 here)
  EXPECT_NEAR(r.scale, r.saturation_scale, 1e-12);
}

TEST(AtacomFilter, ScaleIsTheRatioAppliedWhenTheGuardLimits) {
  Pick s;
  const int n = s.filter.dof();
  const auto& lim = s.robot.model.limits()[3];
  // the elbow at k = -0.02 of its upper limit (no joint margin in Pick's rows), moving toward it
  // at 1 rad/s, inside the velocity limit (about 2.2 rad/s): at 60 Hz with v_s β = 300 one step
  // would overshoot (dt v_s β > 1), so the guard cuts it
  const double half = (lim.upper - lim.lower) / 2, mid = (lim.upper + lim.lower) / 2;
  Eigen::VectorXd q(n), dq = Eigen::VectorXd::Zero(n), out(n);
  q << 0, -0.3, 0, mid + half * std::sqrt(1 - 0.02), 0, 2.0, 0.8;
  dq[3] = 1.0;
  const FilterStep r = s.filter.step(q, dq, out);
  ASSERT_NEAR(r.k_max, -0.02, 1e-9);
  EXPECT_EQ(r.status, FilterStatus::kScaled);
  EXPECT_EQ(r.saturation_scale, 1) << "inside the velocity box";
  EXPECT_LT(r.guard_scale, 0.6) << "the discrete-time guard shortens the step";
  EXPECT_GT(r.guard_scale, 0);
  expectScaleIsTheAppliedRatio(s.filter, r, q, dq, out);
  EXPECT_NEAR(r.scale, r.guard_scale, 1e-12);
  // and both together: the same approach asked for 3x the velocity limit
  dq[3] = 3 * s.filter.config().v_max[3];
  const FilterStep both = s.filter.step(q, dq, out);
  EXPECT_LT(both.saturation_scale, 1);
  EXPECT_LT(both.guard_scale, 1);
  expectScaleIsTheAppliedRatio(s.filter, both, q, dq, out);
  EXPECT_NEAR(both.scale, both.saturation_scale * both.guard_scale, 1e-12) << "u_aux = 0: the factors multiply";
}

TEST(AtacomFilter, ScaleIsTheRatioAppliedWhileCorrecting) {
  // a violated joint limit: error correction (u_aux != 0) pushes back while the policy pushes on
  Pick s;
  const int n = s.filter.dof();
  const auto& lim = s.robot.model.limits()[3];
  Eigen::VectorXd q(n), dq = Eigen::VectorXd::Zero(n), out(n);
  q << 0, -0.3, 0, lim.upper + 0.01, 0, 2.0, 0.8;
  dq[3] = s.filter.config().v_max[3];
  const FilterStep r = s.filter.step(q, dq, out);
  EXPECT_EQ(r.status, FilterStatus::kInfeasible);
  expectScaleIsTheAppliedRatio(s.filter, r, q, dq, out);
  EXPECT_LE(r.saturation_scale, 1);
  EXPECT_LE(r.guard_scale, 1);
  EXPECT_LT(out[3], 0) << "the correction wins";
  EXPECT_GT(s.filter.unscaledVelocity().norm(), 0);
}

TEST(AtacomFilter, ScaleShowsTheBrakeRampHeldAgainstTheFilter) {
  // braking on stale input next to a boundary: the filter bends the ramp down, the deceleration
  // clamp holds it at a_max dt from the last output, so more than the filter's own velocity is
  // sent (scale > 1) and only the guard may still cut it
  Pick s;
  const auto& lim = s.robot.model.limits()[3];
  const double half = (lim.upper - lim.lower) / 2, mid = (lim.upper + lim.lower) / 2;
  Eigen::VectorXd q(7), dq = Eigen::VectorXd::Zero(7), out(7);
  q << 0, -0.3, 0, mid + half * std::sqrt(1 - 0.02), 0, 2.0, 0.8;
  dq[3] = 2.0;
  for (int i = 0; i < 3; ++i) s.filter.step(q, dq, StepTimes{}, out);
  const Eigen::VectorXd previous = out;
  const FilterStep r = s.filter.step(q, dq, StepTimes{1, 0, 1}, out);
  ASSERT_EQ(r.status, FilterStatus::kStale);
  EXPECT_EQ(r.guard_scale, 1);
  EXPECT_GT(r.scale, 1.05);
  // stale: the filter's input is the brake ramp, each joint a_max dt closer to rest
  const FilterConfig& c = s.filter.config();
  Eigen::VectorXd ramp(7);
  for (int j = 0; j < 7; ++j) {
    const double step = c.a_max[j] * c.dt_s;
    ramp[j] = previous[j] > 0 ? std::max(0.0, previous[j] - step) : std::min(0.0, previous[j] + step);
  }
  expectScaleIsTheAppliedRatio(s.filter, r, q, ramp, out);
  EXPECT_NEAR(out[3], ramp[3], 1e-12) << "held at the deceleration limit";
  EXPECT_LT(s.filter.unscaledVelocity()[3], ramp[3]) << "what the filter alone would have sent";
}

// More touching rows than joints (constraints/README.md#when-the-tangent-basis-collapses) is a
// count; whether they lock every direction is
// what bq_sigma_max and touching_sigma_min tell apart.
TEST(AtacomFilter, ReportsWhetherTheTouchingRowsLockEveryDirection) {
  Robot robot = loadBundled("fr3");
  RowSetOptions o;
  o.scene_links = *robot.config.scene_links;
  Eigen::VectorXd q(7), dq = Eigen::VectorXd::Constant(7, 0.3), out(7);
  q << 0, -0.3, 0, -2.2, 0, 2.0, 0.8;
  // (a) every scene sphere below a plane at 2 m: dozens of touching rows, but all of them are
  // heights, which joint 1 (a vertical axis) does not change: H_t has a zero column, B_q keeps
  // joint 1 whole
  ConstraintSet ceiling;
  ceiling.planes.push_back({"ceiling_as_floor", Eigen::Vector3d::UnitZ(), 2.0});
  AtacomFilter heights = AtacomFilter::create(RowSet::build(robot.model, robot.cover, ceiling, o).value(), pickPreset(robot.model)).value();
  const FilterStep a = heights.step(q, dq, out);
  EXPECT_GT(a.touching, 2 * heights.dof());
  EXPECT_TRUE(a.over_constrained);
  EXPECT_LT(a.touching_sigma_min, 1e-9) << "dependent rows: no row moves joint 1";
  EXPECT_GT(a.bq_sigma_max, 0.999) << "so joint 1 passes unchanged";
  // (b) every joint on a limit (and spheres on the table and the boxes): rows along every joint
  // direction, B_q collapses
  Pick s;
  for (int j = 0; j < 7; ++j) q[j] = j % 2 ? robot.model.limits()[static_cast<std::size_t>(j)].upper
                                            : robot.model.limits()[static_cast<std::size_t>(j)].lower;
  const FilterStep b = s.filter.step(q, dq, out);
  EXPECT_GT(b.touching, s.filter.dof());
  EXPECT_TRUE(b.over_constrained);
  EXPECT_GT(b.touching_sigma_min, 0.1) << "independent rows";
  EXPECT_LT(b.bq_sigma_max, 0.2) << "no direction of the policy action keeps more than 20 %";
  // (c) far from everything: B_q about the identity, nothing touching
  q << 0, -0.3, 0, -2.2, 0, 2.0, 0.8;
  const FilterStep free = s.filter.step(q, dq, out);
  EXPECT_EQ(free.touching, 0);
  EXPECT_FALSE(free.over_constrained);
  EXPECT_GT(free.bq_sigma_max, 0.99);
  EXPECT_LE(free.bq_sigma_max, 1);
  EXPECT_EQ(free.touching_sigma_min, std::numeric_limits<double>::infinity());
}

TEST(AtacomFilter, ReportsTheSingularityOfTheTouchingRows) {
  // the iiwa14 straight up (q = 0: every joint moves the flange horizontally, none vertically)
  // with an upper bound on the flange height right at it: one touching row with a zero gradient
  Robot robot = loadBundled("iiwa14");
  Kinematics kin(robot.model);
  const int tip = robot.model.linkIndex("iiwa_link_ee");
  auto touchingAt = [&](const Eigen::VectorXd& q) {
    kin.update(q);
    const double tau = airHockeyPreset(robot.model).atacom.tau;
    RowSetOptions o;
    o.scene_links = {"iiwa_link_7"};
    o.link_points = {{"ee z_high", "iiwa_link_ee", Eigen::Vector3d::Zero(), 2, kin.T_base_link(tip).translation().z() + tau / 2, true}};
    return AtacomFilter::create(RowSet::build(robot.model, robot.cover, ConstraintSet{}, o).value(), airHockeyPreset(robot.model))
        .value();
  };
  Eigen::VectorXd dq = Eigen::VectorXd::Constant(7, 0.2), out(7);
  const Eigen::VectorXd upright = Eigen::VectorXd::Zero(7);
  AtacomFilter singular = touchingAt(upright);
  const FilterStep r = singular.step(upright, dq, out);
  ASSERT_EQ(r.touching, 1);
  EXPECT_EQ(singular.rowSet().describe(r.touching_rows.row[0]), "link_point ee z_high (iiwa_link_ee)");
  EXPECT_LT(r.touching_sigma_min, 1e-9) << "the flange cannot move up or down at q = 0";
  EXPECT_FALSE(r.over_constrained);
  // bent: the same row touching, but the arm can move off it
  Eigen::VectorXd bent(7);
  bent << 0.2, 0.6, 0, -1.0, 0, 0.5, 0;
  AtacomFilter regular = touchingAt(bent);
  const FilterStep b = regular.step(bent, dq, out);
  ASSERT_EQ(b.touching, 1);
  // the value is |(J_k G)_row|: check it against the row itself
  RowSet rows = regular.rowSet();
  Eigen::VectorXd k(rows.rows()), psi(rows.rows());
  Eigen::MatrixXd J(rows.rows(), 7);
  rows.evaluate(bent, k, J, psi);
  const double expected = J.row(b.touching_rows.row[0]).cwiseProduct(regular.config().v_max.transpose()).norm();
  EXPECT_GT(expected, 0.1);
  EXPECT_NEAR(b.touching_sigma_min, expected, 1e-9 * expected);
}

TEST(AtacomFilter, ATimeFromTheFutureIsStale) {
  Pick s;
  Eigen::VectorXd q(7), dq = Eigen::VectorXd::Constant(7, 0.5), out(7);
  q << 0, -0.3, 0, -2.2, 0, 2.0, 0.8;
  auto at = [](double now, double action, double state) {
    StepTimes t;
    t.now_s = now;
    t.action_time_s = action;
    t.state_time_s = state;
    return t;
  };
  EXPECT_EQ(s.filter.step(q, dq, at(1, 1, 1), out).status, FilterStatus::kOk);
  EXPECT_EQ(s.filter.step(q, dq, at(1, 1.5, 1), out).status, FilterStatus::kStale) << "an action issued in the future";
  EXPECT_EQ(s.filter.step(q, dq, at(1, 1, 1.01), out).status, FilterStatus::kStale) << "a state measured in the future";
  EXPECT_EQ(s.filter.step(q, dq, at(1, 1 + 2 * kFutureTolerance_s, 1), out).status, FilterStatus::kStale);
  // within the tolerance: clock rounding, still now (Unix time in a double is good to ~2.4e-7 s)
  const double unix_now = 1.7e9;
  EXPECT_NE(s.filter.step(q, dq, at(unix_now, unix_now + 2.4e-7, unix_now + 2.4e-7), out).status, FilterStatus::kStale);
  EXPECT_NE(s.filter.step(q, dq, at(1, 1 + 0.5 * kFutureTolerance_s, 1), out).status, FilterStatus::kStale);
  // `now` swapped with an older time is no longer taken as fresh input
  EXPECT_EQ(s.filter.step(q, dq, at(0.95, 1.0, 1.0), out).status, FilterStatus::kStale);
  // and a stale step from the future brakes like any other: from rest it stays at rest
  s.filter.reject(out);
  s.filter.step(q, dq, at(2, 3, 2), out);
  EXPECT_LT(out.norm(), 1e-9);
}

TEST(AtacomFilter, CreateFillsEmptyVectorsAndNamesAWrongField) {
  Robot robot = loadBundled("fr3");
  RowSetOptions o;
  o.scene_links = *robot.config.scene_links;
  const RowSet rows = RowSet::build(robot.model, robot.cover, ConstraintSet{}, o).value();
  FilterConfig config = pickPreset(robot.model);
  // empty v_max: the URDF velocity limits (not 1 rad/s); empty a_max: the default deceleration
  config.v_max.resize(0);
  config.a_max.resize(0);
  const auto filled = AtacomFilter::create(rows, config);
  ASSERT_TRUE(filled.ok()) << filled.message();
  EXPECT_EQ(filled->config().v_max, velocityLimits(robot.model));
  EXPECT_EQ(filled->config().v_max, rows.velocityLimits());
  EXPECT_EQ(filled->config().a_max, Eigen::VectorXd::Constant(7, kDefaultDeceleration_radps2));
  // a v_max of the wrong size is an error naming the field, never a silent default
  config.v_max = Eigen::VectorXd::Constant(6, 2.0);
  const auto wrong = AtacomFilter::create(rows, config);
  ASSERT_FALSE(wrong.ok());
  ASSERT_EQ(wrong.errors().size(), 1u) << wrong.message();
  EXPECT_EQ(wrong.error().key, "v_max");
  EXPECT_EQ(wrong.error().str(), "v_max: has 6 entries, the robot has 7 joints");
  EXPECT_THROW(wrong.value(), BadResultAccess);
  // every problem at once
  config.a_max = Eigen::VectorXd::Constant(8, 10.0);
  config.dt_s = -1;
  const auto many = AtacomFilter::create(rows, config);
  ASSERT_FALSE(many.ok());
  EXPECT_EQ(many.errors().size(), 3u) << many.message();
  EXPECT_THAT(many.message(), ::testing::HasSubstr("a_max: has 8 entries, the robot has 7 joints"));
}

}  // namespace
}  // namespace tangent::constraints

namespace tangent::constraints {
namespace {

using namespace tangent::testing;

// FR3 in live mode: the table and workspace from the file, two live box slots, no clearance
// margin (the guarantee is checked tight), at `rate_hz`
struct Live {
  Robot robot = loadBundled("fr3");
  ConstraintSet scene = [] {
    ConstraintSet s;
    s.workspace = Workspace{Eigen::Vector3d(-0.6, -0.9, -0.2), Eigen::Vector3d(1.1, 0.9, 1.4)};
    s.planes.push_back({"table", Eigen::Vector3d::UnitZ(), 0.0});
    return s;
  }();
  FilterConfig config;
  AtacomFilter filter;
  explicit Live(double rate_hz = 60, double object_speed_max_mps = 0.5)
      : config(makeConfig(readFilterFile(std::string(TANGENT_SOURCE_DIR) + "/data/filters/pick_fr3.yaml").value(),
                          robot.model, rate_hz)),
        filter(make(object_speed_max_mps)) {}
  AtacomFilter make(double object_speed_max_mps) {
    RowSetOptions o;
    o.scene_links = *robot.config.scene_links;
    o.live_boxes = 2;
    config.object_speed_max_mps = object_speed_max_mps;
    return AtacomFilter::create(RowSet::build(robot.model, robot.cover, scene, o).value(), config).value();
  }
};

StepTimes at(double now) { return StepTimes{now, now, now}; }

LiveBox cube(const Eigen::Vector3d& center, const Eigen::Vector3d& velocity = Eigen::Vector3d::Zero()) {
  LiveBox b;
  b.active = true;
  b.id = 3;
  b.center_m = center;
  b.size_m = Eigen::Vector3d::Constant(0.1);
  b.velocity_mps = velocity;
  return b;
}

const Eigen::VectorXd kHome = (Eigen::VectorXd(7) << 0, -0.3, 0, -2.2, 0, 2.0, 0.8).finished();

TEST(LiveFilter, BeforeTheFirstSnapshotItBrakes) {
  Live s;
  Eigen::VectorXd dq = Eigen::VectorXd::Constant(7, 0.3), out(7);
  const auto r = s.filter.step(kHome, dq, at(1.0), out);
  EXPECT_EQ(r.status, FilterStatus::kStale);
  EXPECT_EQ(r.stale_inputs, kStalePerception);
  EXPECT_EQ(r.perception_age_s, std::numeric_limits<double>::infinity());
  EXPECT_LT(out.norm(), 1e-12) << "from rest, the brake ramp stays at rest";
  EXPECT_FALSE(s.filter.hasSnapshot());
}

TEST(LiveFilter, TrustedThenInflatedThenStaleAsTheSnapshotAges) {
  Live s;
  const double T = s.config.perception_trust_s, Tb = s.config.perception_brake_s, v = s.config.object_speed_max_mps;
  ConstraintSnapshot snap(2);
  snap.capture_time_s = 10.0;
  snap.boxes[0] = cube(Eigen::Vector3d(0.6, 0.3, 0.05), Eigen::Vector3d(0, -0.2, 0));
  ASSERT_EQ(s.filter.setSnapshot(snap), SnapshotProblem::kOk);
  Eigen::VectorXd dq = Eigen::VectorXd::Constant(7, 0.1), out(7);
  struct Expect {
    double age, inflation;
    bool stale;
  };
  for (const Expect e : {Expect{0.0, 0, false}, Expect{T / 2, 0, false}, Expect{T, 0, false},
                         Expect{(T + Tb) / 2, v * ((T + Tb) / 2 - T), false}, Expect{Tb, v * (Tb - T), false},
                         Expect{Tb + 0.01, v * (Tb - T), true}, Expect{100, v * (Tb - T), true},
                         Expect{-0.01, 0, true}}) {
    s.filter.reject(out);  // every case from rest
    const auto r = s.filter.step(kHome, dq, at(10.0 + e.age), out);
    EXPECT_NEAR(r.perception_age_s, e.age, 1e-12) << e.age;
    EXPECT_NEAR(r.perception_inflation_m, e.inflation, 1e-12) << e.age;
    EXPECT_EQ(r.status == FilterStatus::kStale, e.stale) << e.age << " " << toString(r.status);
    EXPECT_EQ(r.stale_inputs, e.stale ? kStalePerception : 0) << e.age;
    const auto& timing = s.filter.rowSet().liveTiming();
    EXPECT_NEAR(timing.extrapolate_s, std::clamp(e.age, 0.0, T), 1e-12) << e.age;
    EXPECT_EQ(timing.drift, e.age <= T) << e.age;
  }
  // a fresh snapshot brings it back
  snap.capture_time_s = 200.0;
  ASSERT_EQ(s.filter.setSnapshot(snap), SnapshotProblem::kOk);
  EXPECT_NE(s.filter.step(kHome, dq, at(200.01), out).status, FilterStatus::kStale);
}

// Perception saw more obstacles than the filter has slots: the ones without a slot are in no
// row, so a fresh snapshot that says so brakes, and the next complete one does not.
TEST(LiveFilter, ASnapshotMissingObstaclesBrakes) {
  Live s;
  ConstraintSnapshot snap(2);
  snap.capture_time_s = 5.0;
  snap.boxes[0] = cube(Eigen::Vector3d(0.6, 0.3, 0.05));
  snap.untracked = 3;
  ASSERT_EQ(s.filter.setSnapshot(snap), SnapshotProblem::kOk);
  Eigen::VectorXd dq = Eigen::VectorXd::Constant(7, 0.1), out(7);
  auto r = s.filter.step(kHome, dq, at(5.01), out);
  EXPECT_EQ(r.status, FilterStatus::kStale);
  EXPECT_EQ(r.stale_inputs, kPerceptionIncomplete);
  EXPECT_LT(out.norm(), 1e-12) << "from rest, the brake ramp stays at rest";
  snap.capture_time_s = 5.02;
  snap.untracked = 0;
  ASSERT_EQ(s.filter.setSnapshot(snap), SnapshotProblem::kOk);
  r = s.filter.step(kHome, dq, at(5.03), out);
  EXPECT_NE(r.status, FilterStatus::kStale);
  EXPECT_EQ(r.stale_inputs, 0);
  EXPECT_GT(out.norm(), 0.0);
}

TEST(LiveFilter, ARefusedSnapshotLeavesThePreviousOneAgeing) {
  Live s;
  ConstraintSnapshot snap(2);
  snap.capture_time_s = 1.0;
  snap.boxes[1] = cube(Eigen::Vector3d(0.6, 0.3, 0.05));
  ASSERT_EQ(s.filter.setSnapshot(snap), SnapshotProblem::kOk);
  ConstraintSnapshot bad = snap;
  bad.capture_time_s = 1.3;
  bad.boxes[1].center_m.x() = std::nan("");
  int slot = -1;
  EXPECT_EQ(s.filter.setSnapshot(bad, &slot), SnapshotProblem::kNotFinite);
  EXPECT_EQ(slot, 1);
  bad.boxes[1] = snap.boxes[1];
  bad.capture_time_s = std::nan("");
  EXPECT_EQ(s.filter.setSnapshot(bad), SnapshotProblem::kNotFinite);
  EXPECT_EQ(s.filter.setSnapshot(ConstraintSnapshot(3)), SnapshotProblem::kCapacity);
  EXPECT_EQ(s.filter.snapshotCaptureTime(), 1.0);
  Eigen::VectorXd dq = Eigen::VectorXd::Zero(7), out(7);
  EXPECT_NEAR(s.filter.step(kHome, dq, at(1.35), out).perception_age_s, 0.35, 1e-12);
  EXPECT_EQ(s.filter.rowSet().liveBox(1).center_m, snap.boxes[1].center_m);
}

// The smallest clearance between the robot's scene spheres and a true box over a run.
double clearance(const Robot& robot, const Eigen::VectorXd& q, const LiveBox& truth) {
  Kinematics kin(robot.model);
  kin.update(q);
  double best = std::numeric_limits<double>::infinity();
  for (const auto& link : *robot.config.scene_links) {
    const auto* spheres = robot.cover.find(link);
    if (!spheres) continue;
    for (const auto& sp : spheres->spheres) {
      const Eigen::Vector3d x = kin.pointInBase(robot.model.linkIndex(link), sp.center_link_m);
      best = std::min(best, boxSignedDistance(x, truth.center_m, truth.R_base_box, truth.size_m, nullptr) - sp.radius_m);
    }
  }
  return best;
}

// The guarantee of constraints/README.md#live-boxes-and-stale-perception in closed loop: a box
// slides at 0.3 m/s toward the hand of an arm told to hold still; perception sees it once (with
// its tracked velocity) and then goes silent. Up to the brake age the filter moves the arm out of
// the way of every place the box can have reached, so the true box never gets closer than 1 mm
// into the spheres; without the inflation (v̄ = 0, the negative control) the box runs into them.
double worstClearance(double object_speed_max_mps, double box_speed_mps, int* stale_steps) {
  Live s(1000, object_speed_max_mps);
  Kinematics kin(s.robot.model);
  kin.update(kHome);
  const Eigen::Vector3d hand = kin.pointInBase(s.robot.model.linkIndex("fr3_hand"), Eigen::Vector3d::Zero());
  // beside the hand, 10 cm from the nearest sphere: it arrives after a third of a second
  LiveBox truth = cube(hand, Eigen::Vector3d(0, -box_speed_mps, 0));
  while (clearance(s.robot, kHome, truth) < 0.1) truth.center_m.y() += 0.002;
  ConstraintSnapshot snap(2);
  snap.capture_time_s = 0;
  snap.boxes[0] = truth;
  EXPECT_EQ(s.filter.setSnapshot(snap), SnapshotProblem::kOk);
  Eigen::VectorXd q = kHome, hold = Eigen::VectorXd::Zero(7), dq(7);
  const double dt = s.config.dt_s;
  double worst = std::numeric_limits<double>::infinity();
  *stale_steps = 0;
  for (int i = 0; i * dt <= s.config.perception_brake_s; ++i) {
    const double t = i * dt;
    truth.center_m = snap.boxes[0].center_m + t * truth.velocity_mps;
    worst = std::min(worst, clearance(s.robot, q, truth));
    const auto r = s.filter.step(q, hold, at(t), dq);
    *stale_steps += r.status == FilterStatus::kStale;
    q += dt * dq;
  }
  return worst;
}

TEST(LiveFilter, InflationKeepsTheArmClearOfABoxNoOneSeesMoving) {
  int stale = 0;
  const double guarded = worstClearance(0.3, 0.3, &stale);
  EXPECT_GE(guarded, -1e-3);
  EXPECT_EQ(stale, 0) << "the run ends at the brake age";
  const double unguarded = worstClearance(0.0, 0.3, &stale);
  std::printf("worst true clearance: %.4f m inflated, %.4f m without inflation\n", guarded, unguarded);
  EXPECT_LT(unguarded, -0.01) << "the negative control: without inflation the box runs into the arm";
}

}  // namespace
}  // namespace tangent::constraints
