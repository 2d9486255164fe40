// PolicyRunner: which action of which chunk is in effect at every control step, interpolation
// values, chunk replacement, staleness, NaN handling, and that it drives AtacomFilter::step with
// exactly the inputs a caller would.
#include "tangent/constraints/policy_runner.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../common/scenarios.hpp"

namespace tangent::constraints {
namespace {

using namespace tangent::testing;

struct Rig {
  Robot robot = loadBundled("fr3");
  ConstraintSet scene = [] {
    std::mt19937 rng(11);
    return tableWithBoxes(rng, 1);
  }();
  double rate_hz;
  AtacomFilter filter;
  Eigen::VectorXd q = (Eigen::VectorXd(7) << 0, -0.3, 0, -2.2, 0, 2.0, 0.8).finished();
  explicit Rig(double rate = 60) : rate_hz(rate), filter(make()) {}
  AtacomFilter make() {
    RowSetOptions o;
    o.scene_links = *robot.config.scene_links;
    const auto file = readFilterFile(std::string(TANGENT_SOURCE_DIR) + "/data/filters/pick_fr3.yaml").value();
    return AtacomFilter::create(RowSet::build(robot.model, robot.cover, scene, o).value(), makeConfig(file, robot.model, rate_hz))
        .value();
  }
};

// a chunk whose action i is (i + 1) * 0.01 * (1, -1, 1, ...) so every index is recognisable
Eigen::MatrixXd numberedChunk(int n, int count, double offset = 0) {
  Eigen::MatrixXd a(n, count);
  for (int i = 0; i < count; ++i)
    for (int j = 0; j < n; ++j) a(j, i) = (offset + (i + 1) * 0.01) * (j % 2 ? -1 : 1);
  return a;
}

TEST(PolicyRunner, ZeroOrderHoldPicksTheDueActionAt60HzAnd1kHz) {
  for (double rate : {60.0, 1000.0}) {
    Rig s(rate);
    PolicyRunner runner(s.filter, {15, 10, 8, Interpolation::kZeroOrderHold});
    const Eigen::MatrixXd chunk = numberedChunk(7, 10);
    ASSERT_EQ(runner.submit(0.0, chunk), SubmitResult::kAccepted);
    Eigen::VectorXd dq(7);
    const int steps = static_cast<int>(0.6 * rate);
    for (int k = 0; k < steps; ++k) {
      const double t = k / rate;
      const RunnerStep r = runner.step(s.q, t, t, dq);
      // 15 Hz actions: action i covers [i/15, (i+1)/15); only the first 8 are executed
      const int due = static_cast<int>(std::floor(k * 15 / rate + 1e-9));
      const int expected = std::min(due, 7);
      ASSERT_EQ(r.action, expected) << "rate " << rate << " step " << k;
      EXPECT_EQ(r.chunk, 0);
      EXPECT_EQ(r.window_ended, due >= 8) << k;
      EXPECT_EQ(runner.action(), chunk.col(expected)) << k;
      EXPECT_EQ(runner.jointAction(), chunk.col(expected));
    }
  }
  // at 60 Hz exactly four control steps per 15 Hz action: steps 0-3 -> a_0, 4-7 -> a_1, ...
  Rig s;
  PolicyRunner runner(s.filter, {15, 10, 8, Interpolation::kZeroOrderHold});
  runner.submit(0.0, numberedChunk(7, 10));
  Eigen::VectorXd dq(7);
  int seen[8] = {};
  for (int k = 0; k < 32; ++k) ++seen[runner.step(s.q, k / 60.0, k / 60.0, dq).action];
  for (int i = 0; i < 8; ++i) EXPECT_EQ(seen[i], 4) << "action " << i;
}

TEST(PolicyRunner, LinearInterpolationBetweenActionsAndHoldsTheWindowEnd) {
  Rig s;
  PolicyRunner runner(s.filter, {15, 10, 8, Interpolation::kLinear});
  const Eigen::MatrixXd chunk = numberedChunk(7, 10);
  runner.submit(0.0, chunk);
  Eigen::VectorXd dq(7);
  for (int k = 0; k < 40; ++k) {
    const double t = k / 60.0;
    const RunnerStep r = runner.step(s.q, t, t, dq);
    Eigen::VectorXd expected;
    if (k < 32) {
      const int i = k / 4;
      const double frac = (k % 4) / 4.0;
      expected = chunk.col(i) + frac * (chunk.col(i + 1) - chunk.col(i));
      EXPECT_EQ(r.action, i);
    } else {
      expected = chunk.col(8);  // where the interpolation of the last executed interval arrived
      EXPECT_TRUE(r.window_ended);
    }
    EXPECT_LT((runner.action() - expected).cwiseAbs().maxCoeff(), 1e-12) << "step " << k;
  }
  // a chunk that holds exactly `execute` actions has no a_M: the last interval holds a_{M-1}
  Rig s2;
  PolicyRunner short_runner(s2.filter, {15, 10, 8, Interpolation::kLinear});
  const Eigen::MatrixXd eight = numberedChunk(7, 8);
  short_runner.submit(0.0, eight);
  short_runner.step(s2.q, 29 / 60.0, 29 / 60.0, dq);  // inside the last interval (i = 7)
  EXPECT_EQ(short_runner.action(), eight.col(7));
  short_runner.step(s2.q, 0.6, 0.6, dq);
  EXPECT_EQ(short_runner.action(), eight.col(7));
}

TEST(PolicyRunner, NewChunksReplaceTheCurrentOneWhenDue) {
  Rig s;
  PolicyRunner runner(s.filter, {15, 10, 8, Interpolation::kZeroOrderHold});
  Eigen::VectorXd dq(7);
  const Eigen::MatrixXd first = numberedChunk(7, 10), second = numberedChunk(7, 10, 0.5), third = numberedChunk(7, 10, 1.0);
  ASSERT_EQ(runner.submit(0.0, first), SubmitResult::kAccepted);
  EXPECT_EQ(runner.step(s.q, 0.2, 0.2, dq).action, 3);
  // the next chunk arrives with latency: issued at 0.25 (its observation), received at 0.3
  ASSERT_EQ(runner.submit(0.25, second), SubmitResult::kAccepted);
  RunnerStep r = runner.step(s.q, 0.3, 0.3, dq);
  EXPECT_EQ(r.chunk, 1);
  EXPECT_EQ(r.action, 0);  // floor((0.3 - 0.25) * 15) = 0
  EXPECT_EQ(runner.action(), second.col(0));
  r = runner.step(s.q, 0.25 + 1.5 / 15, 0.25 + 1.5 / 15, dq);
  EXPECT_EQ(r.action, 1) << "latency alignment: the actions already due are skipped";
  // a chunk for the future waits until its time, the current one keeps running
  ASSERT_EQ(runner.submit(0.6, third), SubmitResult::kAccepted);
  r = runner.step(s.q, 0.55, 0.55, dq);
  EXPECT_EQ(r.chunk, 1);
  EXPECT_EQ(r.action, 4);
  r = runner.step(s.q, 0.6, 0.6, dq);
  EXPECT_EQ(r.chunk, 2);
  EXPECT_EQ(runner.action(), third.col(0));
  // going back in time and wrong shapes are refused and change nothing
  EXPECT_EQ(runner.submit(0.5, first), SubmitResult::kOutOfOrder);
  EXPECT_EQ(runner.submit(0.7, Eigen::MatrixXd::Zero(6, 10)), SubmitResult::kWrongSize);
  EXPECT_EQ(runner.submit(0.7, Eigen::MatrixXd::Zero(7, 11)), SubmitResult::kWrongSize);
  EXPECT_EQ(runner.submit(0.7, Eigen::MatrixXd::Zero(7, 0)), SubmitResult::kWrongSize);
  r = runner.step(s.q, 0.65, 0.65, dq);
  EXPECT_EQ(r.chunk, 2);
  EXPECT_EQ(runner.action(), third.col(0));
  // of two waiting chunks the later submission wins
  runner.submit(1.0, first);
  runner.submit(1.0, second);
  r = runner.step(s.q, 1.0, 1.0, dq);
  EXPECT_EQ(r.chunk, 4);
  EXPECT_EQ(runner.action(), second.col(0));
}

TEST(PolicyRunner, BrakesWhenNoChunkComesWithinTheStaleAge) {
  Rig s;
  PolicyRunner runner(s.filter, {15, 10, 8, Interpolation::kZeroOrderHold});
  Eigen::VectorXd dq(7), previous = Eigen::VectorXd::Zero(7);
  // before the first chunk: stale, and at rest it stays at rest
  RunnerStep r = runner.step(s.q, 0.0, 0.0, dq);
  EXPECT_EQ(r.filter.status, FilterStatus::kStale);
  EXPECT_EQ(r.chunk, -1);
  EXPECT_LT(dq.norm(), 1e-12);
  const Eigen::MatrixXd chunk = Eigen::MatrixXd::Constant(7, 10, 0.4);
  runner.submit(1.0 / 60, chunk);
  const double dt = 1.0 / 60, window_end = 1.0 / 60 + 8 / 15.0, stale_after = s.filter.config().stale_after_s;
  int stale_steps = 0;
  for (int k = 1; k < 80; ++k) {
    const double t = k * dt;
    r = runner.step(s.q, t, t, dq);
    const bool expect_stale = t - window_end > stale_after + 1e-12;
    if (std::abs(t - window_end - stale_after) < 1e-9) continue;  // on the boundary either is right
    EXPECT_EQ(r.filter.status == FilterStatus::kStale, expect_stale) << "t " << t;
    if (expect_stale) {
      ++stale_steps;
      // braking within the deceleration limit (a_max 10 rad/s^2), never speeding up
      EXPECT_LE((dq - previous).cwiseAbs().maxCoeff(), 10 * dt + 1e-9) << t;
      EXPECT_LE(dq.cwiseAbs().maxCoeff(), previous.cwiseAbs().maxCoeff() + 1e-12) << t;
    } else {
      EXPECT_GT(dq.norm(), 0.5) << "moving while the chunk is fresh, t " << t;
    }
    previous = dq;
  }
  EXPECT_GT(stale_steps, 20);
  EXPECT_LT(dq.norm(), 1e-9) << "stopped";
  // a new chunk ends the braking
  runner.submit(80 * dt, chunk);
  r = runner.step(s.q, 80 * dt, 80 * dt, dq);
  EXPECT_NE(r.filter.status, FilterStatus::kStale);
}

TEST(PolicyRunner, AStateFromTheFutureIsStale) {
  Rig s;
  PolicyRunner runner(s.filter, {15, 10, 8, Interpolation::kZeroOrderHold});
  runner.submit(0.0, Eigen::MatrixXd::Constant(7, 10, 0.2));
  Eigen::VectorXd dq(7);
  EXPECT_EQ(runner.step(s.q, 0.1, 0.1, dq).filter.status, FilterStatus::kOk);
  // the state stamped after now (e.g. now and state time swapped): stale, not fresh
  EXPECT_EQ(runner.step(s.q, 0.1, 0.2, dq).filter.status, FilterStatus::kStale);
  EXPECT_EQ(runner.step(s.q, 0.15, 0.1, dq).filter.status, FilterStatus::kOk) << "0.05 s old is not stale";
}

TEST(PolicyRunner, DrivesTheFilterWithTheInEffectAction) {
  // the runner's output equals a second, identical filter stepped by hand with the action in effect
  Rig a, b;
  PolicyRunner runner(a.filter, {15, 10, 8, Interpolation::kLinear});
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  auto random_chunk = [&] { return Eigen::MatrixXd(Eigen::MatrixXd::NullaryExpr(7, 10, [&] { return u(rng); })); };
  Eigen::MatrixXd chunk = random_chunk();
  runner.submit(0.0, chunk);
  Eigen::VectorXd q = a.q, dq_runner(7), dq_direct(7);
  for (int k = 0; k < 200; ++k) {
    const double t = k / 60.0;
    if (k % 8 == 0 && k > 0) {
      chunk = random_chunk();
      runner.submit(t, chunk);
    }
    const RunnerStep r = runner.step(q, t, t, dq_runner);
    const double issued = std::min(t, 8 * (k / 8) / 60.0 + 8 / 15.0);
    const FilterStep d = b.filter.step(q, runner.jointAction(), StepTimes{t, issued, t}, dq_direct);
    ASSERT_EQ(dq_runner, dq_direct) << k;
    ASSERT_EQ(r.filter.status, d.status) << k;
    q += dq_runner / 60.0;
  }
}

TEST(PolicyRunner, NanInAnyInputGivesZeroAndInvalid) {
  Rig s;
  PolicyRunner runner(s.filter, {15, 10, 8, Interpolation::kZeroOrderHold});
  Eigen::MatrixXd chunk = Eigen::MatrixXd::Constant(7, 10, 0.2);
  chunk(3, 2) = std::nan("");  // action 2 is poisoned
  runner.submit(0.0, chunk);
  Eigen::VectorXd dq(7);
  for (int k = 0; k < 16; ++k) {
    dq.setConstant(42);
    const RunnerStep r = runner.step(s.q, k / 60.0, k / 60.0, dq);
    const bool poisoned = k / 4 == 2;
    EXPECT_EQ(r.filter.status == FilterStatus::kInvalid, poisoned) << k;
    if (poisoned) {
      EXPECT_EQ(dq, Eigen::VectorXd::Zero(7));
    }
    EXPECT_TRUE(dq.allFinite());
  }
  Eigen::VectorXd bad_q = s.q;
  bad_q[1] = INFINITY;
  EXPECT_EQ(runner.step(bad_q, 0.3, 0.3, dq).filter.status, FilterStatus::kInvalid);
  EXPECT_EQ(runner.step(s.q, std::nan(""), 0.3, dq).filter.status, FilterStatus::kInvalid);
  EXPECT_EQ(runner.step(s.q, 0.3, std::nan(""), dq).filter.status, FilterStatus::kInvalid);
  EXPECT_EQ(dq, Eigen::VectorXd::Zero(7));
  ASSERT_EQ(runner.submit(std::nan(""), Eigen::MatrixXd::Zero(7, 10)), SubmitResult::kAccepted);
  EXPECT_EQ(runner.step(s.q, 0.4, 0.4, dq).filter.status, FilterStatus::kInvalid);
  // a good chunk afterwards recovers
  runner.submit(0.5, Eigen::MatrixXd::Constant(7, 10, 0.2));
  EXPECT_NE(runner.step(s.q, 0.5, 0.5, dq).filter.status, FilterStatus::kInvalid);
}

TEST(PolicyRunner, CartesianActionsAreMappedAtTheCurrentConfiguration) {
  Robot robot = loadBundled("iiwa14");
  const auto file = readFilterFile(std::string(TANGENT_SOURCE_DIR) + "/data/filters/air_hockey_iiwa14.yaml").value();
  AtacomFilter filter =
      AtacomFilter::create(RowSet::build(robot.model, robot.cover, ConstraintSet{}, file.rows).value(), makeConfig(file, robot.model))
          .value();
  CartesianPolicy cartesian(robot.model);
  CartesianPolicy reference(robot.model);
  PolicyRunner runner(filter, {12.5, 16, 16, Interpolation::kZeroOrderHold}, &cartesian);
  EXPECT_EQ(runner.actionDim(), 2);
  Eigen::MatrixXd chunk(2, 16);
  for (int i = 0; i < 16; ++i) chunk.col(i) << 0.1 * std::cos(i), 0.1 * std::sin(i);
  ASSERT_EQ(runner.submit(0.0, chunk), SubmitResult::kAccepted);
  EXPECT_EQ(runner.submit(0.0, Eigen::MatrixXd::Zero(7, 16)), SubmitResult::kWrongSize);
  Eigen::VectorXd q(7), dq(7), expected(7);
  q << 0.3291, 1.416, 0.5264, -0.5442, -0.7982, 0.6595, -0.2795;
  for (int k = 0; k < 50; ++k) {
    const double t = k / 50.0;
    const RunnerStep r = runner.step(q, t, t, dq);
    ASSERT_TRUE(reference.map(q, chunk.col(r.action), expected));
    EXPECT_LT((runner.jointAction() - expected).norm(), 1e-12) << k;
    q += dq / 50.0;
  }
  Eigen::MatrixXd poisoned = chunk;
  poisoned(1, 0) = std::nan("");
  runner.submit(1.0, poisoned);
  EXPECT_EQ(runner.step(q, 1.0, 1.0, dq).filter.status, FilterStatus::kInvalid);
  EXPECT_EQ(dq, Eigen::VectorXd::Zero(7));
}

TEST(PolicyRunner, BadConfigurationsAreRefused) {
  Rig s;
  EXPECT_THROW((PolicyRunner(s.filter, {0, 10, 8, Interpolation::kLinear})), std::invalid_argument);
  EXPECT_THROW((PolicyRunner(s.filter, {std::nan(""), 10, 8, Interpolation::kLinear})), std::invalid_argument);
  EXPECT_THROW((PolicyRunner(s.filter, {15, 10, 11, Interpolation::kLinear})), std::invalid_argument);
  EXPECT_THROW((PolicyRunner(s.filter, {15, 0, 0, Interpolation::kLinear})), std::invalid_argument);
  Robot iiwa = loadBundled("iiwa14");
  CartesianPolicy other(iiwa.model, {});
  EXPECT_NO_THROW((PolicyRunner(s.filter, {15, 10, 8, Interpolation::kLinear}, &other))) << "both have 7 joints";
  // a 4-joint arm (the FR3 cut at link 4) cannot feed a 7-joint filter
  const auto four = RobotModel::loadUrdf(std::string(TANGENT_SOURCE_DIR) + "/data/robots/fr3/fr3.urdf", "base", "fr3_link4");
  ASSERT_TRUE(four.ok()) << four.message();
  CartesianPolicy short_arm(*four, {});
  EXPECT_THROW((PolicyRunner(s.filter, {15, 10, 8, Interpolation::kLinear}, &short_arm)), std::invalid_argument);
}

}  // namespace
}  // namespace tangent::constraints
