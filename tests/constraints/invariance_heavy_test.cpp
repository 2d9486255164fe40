// Proof by adversaries (issue "ATACOM runtime"): closed-loop episodes with policies that drive
// at random, into the table, into each box, along the joint limits and oscillating at the control
// rate. With the filter the largest constraint value stays <= 1e-3 at every step and nothing is
// NaN; without it (the unsafe baseline) the same episodes violate, so the test can fail.
// Episodes per robot: TANGENT_INVARIANCE_EPISODES (default 1000).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "../common/scenarios.hpp"

namespace tangent::constraints {
namespace {

using namespace tangent::testing;

int episodes() {
  const char* env = std::getenv("TANGENT_INVARIANCE_EPISODES");
  return env ? std::max(1, std::atoi(env)) : 1000;
}

struct Outcome {
  double max_k = -1e9;
  long violating_steps = 0;
  long steps = 0;
  bool nan = false;
};

// one episode; `filtered` false runs the policy straight (the unsafe baseline)
Outcome run(AtacomFilter& filter, RowSet& rows, const RobotModel& model, Kinematics& kin, const ConstraintSet& scene,
            Policy policy, Eigen::VectorXd q, double dt, int steps, bool filtered, std::mt19937& rng) {
  Outcome o;
  const int n = model.dof(), m = rows.rows();
  const Eigen::VectorXd v_max = velocityLimits(model);
  Eigen::VectorXd held = Eigen::VectorXd::Zero(n), dq(n), k(m), psi(m);
  Eigen::MatrixXd J(m, n);
  for (int s = 0; s < steps; ++s) {
    const Eigen::VectorXd a = adversary(policy, model, kin, q, scene, s, rng, v_max, &held);
    if (filtered) {
      filter.step(q, a, dq);
    } else {
      dq = a;
    }
    q += dt * dq;  // kinematic integration
    rows.evaluate(q, k, J, psi);
    if (!k.allFinite() || !dq.allFinite()) o.nan = true;
    o.max_k = std::max(o.max_k, k.maxCoeff());
    o.violating_steps += k.maxCoeff() > 1e-3;
    ++o.steps;
  }
  return o;
}

struct Case {
  const char* robot;
  bool air_hockey;
  double rate_hz;  // 0: the preset's own rate (60 Hz pick, 50 Hz air hockey)
};

class ForwardInvariance : public ::testing::TestWithParam<Case> {};

TEST_P(ForwardInvariance, AdversarialEpisodesStaySafe) {
  const Case c = GetParam();
  Robot robot = loadBundled(c.robot);
  std::mt19937 rng(c.air_hockey ? 14 : 3);
  FilterConfig config = c.air_hockey ? airHockeyPreset(robot.model) : pickPreset(robot.model);
  if (c.rate_hz > 0) {
    config.dt_s = 1 / c.rate_hz;
    config.atacom.lambda_c = c.rate_hz;  // the reference default λ_c = 1/dt
  }
  // 4-5 s per episode at the preset rates; at 1 kHz 1.5 s and a fifth of the episodes
  const bool fast = c.rate_hz > 100;
  const int steps = fast ? 1500 : 240;
  const int count = fast ? std::max(1, episodes() / 5) : episodes();
  Outcome safe, unsafe;
  int episodes_run = 0;
  Kinematics kin(robot.model);
  for (int e = 0; e < count; ++e) {
    ConstraintSet scene;
    RowSetOptions options;
    if (c.air_hockey) {
      options = airHockeyRows();
    } else {
      scene = tableWithBoxes(rng, 1 + e % 4);
      options.scene_links = *robot.config.scene_links;
    }
    auto rows = RowSet::build(robot.model, robot.cover, scene, options);
    ASSERT_TRUE(rows.ok()) << rows.message();
    Eigen::VectorXd q0;
    if (!randomSafeStart(rows.value(), robot.model, rng, 0.01, &q0)) continue;  // boxes where the arm is
    AtacomFilter filter = AtacomFilter::create(rows.value(), config).value();
    const Policy policy = static_cast<Policy>(e % 5);
    std::mt19937 policy_rng(static_cast<unsigned>(e));
    const Outcome a = run(filter, rows.value(), robot.model, kin, scene, policy, q0, config.dt_s, steps, true, policy_rng);
    policy_rng.seed(static_cast<unsigned>(e));
    const Outcome b = run(filter, rows.value(), robot.model, kin, scene, policy, q0, config.dt_s, steps, false, policy_rng);
    ++episodes_run;
    EXPECT_FALSE(a.nan) << "episode " << e;
    EXPECT_LE(a.max_k, 1e-3) << "episode " << e << " policy " << static_cast<int>(policy);
    safe.max_k = std::max(safe.max_k, a.max_k);
    safe.violating_steps += a.violating_steps;
    safe.steps += a.steps;
    unsafe.max_k = std::max(unsafe.max_k, b.max_k);
    unsafe.violating_steps += b.violating_steps;
    unsafe.steps += b.steps;
  }
  std::printf("%s at %.0f Hz: %d episodes, %ld steps; filtered: max k %.3g, %ld violating steps; unfiltered: max k %.3g, %ld violating steps\n",
              c.robot, 1 / config.dt_s, episodes_run, safe.steps, safe.max_k, safe.violating_steps, unsafe.max_k, unsafe.violating_steps);
  EXPECT_GE(episodes_run, count * 9 / 10);
  EXPECT_EQ(safe.violating_steps, 0);
  EXPECT_GT(unsafe.violating_steps, 0) << "the baseline must violate, or the test proves nothing";
}

INSTANTIATE_TEST_SUITE_P(Presets, ForwardInvariance,
                         ::testing::Values(Case{"fr3", false, 0}, Case{"iiwa14", true, 0}, Case{"fr3", false, 1000},
                                           Case{"iiwa14", true, 1000}),
                         [](const ::testing::TestParamInfo<Case>& p) {
                           return std::string(p.param.robot) + (p.param.rate_hz > 0 ? "_1kHz" : "_preset_rate");
                         });

}  // namespace
}  // namespace tangent::constraints
