// CartesianPolicy: its Jacobian against finite differences of forward kinematics, the mapped
// velocity against the finite-difference Jacobian, damping at and near a singular arm, and NaN.
#include "tangent/constraints/cartesian_policy.hpp"

#include <gtest/gtest.h>

#include <Eigen/SVD>

#include <random>

#include "../common/jacobian_check.hpp"
#include "../common/scenarios.hpp"

namespace tangent::constraints {
namespace {

using namespace tangent::testing;

Eigen::VectorXd randomQ(const RobotModel& m, std::mt19937& rng) {
  Eigen::VectorXd q(m.dof());
  for (int j = 0; j < m.dof(); ++j) {
    const auto& lim = m.limits()[static_cast<std::size_t>(j)];
    q[j] = std::uniform_real_distribution<double>(lim.lower + 0.1, lim.upper - 0.1)(rng);
  }
  return q;
}

TEST(CartesianPolicy, JacobianMatchesFiniteDifferencesOfForwardKinematics) {
  for (const char* name : {"iiwa14", "fr3"}) {
    Robot robot = loadBundled(name);
    CartesianPolicyConfig config;
    config.point_link_m = Eigen::Vector3d(0.01, -0.02, 0.05);  // off the flange axis on purpose
    for (auto axes : {std::array<bool, 3>{true, true, false}, std::array<bool, 3>{true, true, true},
                      std::array<bool, 3>{false, true, true}}) {
      config.axes = axes;
      CartesianPolicy policy(robot.model, config);
      CartesianPolicy fk(robot.model, config);
      std::mt19937 rng(17);
      for (int trial = 0; trial < 10; ++trial) {
        const Eigen::VectorXd q = randomQ(robot.model, rng);
        Eigen::VectorXd dq(robot.model.dof());
        ASSERT_TRUE(policy.map(q, Eigen::VectorXd::Zero(policy.dim()), dq));
        const Eigen::MatrixXd J = policy.jacobian();
        EXPECT_TRUE(jacobianMatchesFiniteDifferences([&](const Eigen::VectorXd& x) { return fk.position(x); }, J, q))
            << name << " trial " << trial;
      }
    }
  }
}

TEST(CartesianPolicy, MapsTheVelocityAwayFromSingularities) {
  Robot robot = loadBundled("iiwa14");
  CartesianPolicy policy(robot.model);
  CartesianPolicy fk(robot.model);
  const double lambda2 = policy.config().damping_m * policy.config().damping_m;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::VectorXd q = randomQ(robot.model, rng);
    // the finite-difference Jacobian of the x-y position, independent of the analytic one
    Eigen::MatrixXd J_fd(2, 7);
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp[j] += 1e-6;
      qm[j] -= 1e-6;
      J_fd.col(j) = (fk.position(qp) - fk.position(qm)) / 2e-6;
    }
    const double sigma_min = Eigen::JacobiSVD<Eigen::MatrixXd>(J_fd).singularValues()[1];
    const Eigen::Vector2d v(u(rng), u(rng));
    Eigen::VectorXd dq(7);
    ASSERT_TRUE(policy.map(q, v, dq));
    // the Tikhonov optimality condition Jᵀ(J q̇ - v) + λ² q̇ = 0 holds everywhere
    const Eigen::MatrixXd J = policy.jacobian();
    EXPECT_LT((J.transpose() * (J * dq - v) + lambda2 * dq).norm(), 1e-12 * (1 + dq.norm()));
    // the commanded velocity is produced up to the damping bias λ²/σ_min² (plus the FD error)
    if (sigma_min > 0.1) {
      ++checked;
      EXPECT_LE((J_fd * dq - v).norm(), lambda2 / (sigma_min * sigma_min) * v.norm() + 1e-6) << trial;
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(CartesianPolicy, DampingBoundsTheJointVelocityAtAndNearASingularity) {
  // iiwa14 straight up (q = 0): joints 1, 3, 5, 7 turn about the vertical through the tip and
  // joints 2, 4, 6 all move it along x, so no joint velocity moves the tip along y
  Robot robot = loadBundled("iiwa14");
  CartesianPolicy policy(robot.model);
  const double lambda = policy.config().damping_m;
  Eigen::VectorXd dq(7);
  const Eigen::Vector2d vy(0, 1);
  ASSERT_TRUE(policy.map(Eigen::VectorXd::Zero(7), vy, dq));
  EXPECT_LT(dq.norm(), 1e-12) << "an impossible direction is not chased";
  EXPECT_LT(policy.jacobian().row(1).norm(), 1e-12);
  // near the singularity: the pseudo-inverse grows like 1/σ, the damped map stays below 1/(2λ)
  for (double eps : {1e-1, 1e-2, 1e-3, 1e-4}) {
    Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
    q[1] = eps;  // shoulder slightly bent
    q[2] = 0.5;
    q[3] = eps;
    ASSERT_TRUE(policy.map(q, vy, dq));
    const Eigen::MatrixXd J = policy.jacobian();
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinU | Eigen::ComputeThinV);
    const Eigen::VectorXd pinv = svd.solve(Eigen::Vector2d(vy));
    EXPECT_LE(dq.norm(), vy.norm() / (2 * lambda) * (1 + 1e-12)) << eps;
    if (svd.singularValues()[1] < lambda) {
      EXPECT_LT(dq.norm(), 0.5 * pinv.norm()) << eps;
    }
    // and it still moves the right way: the tip velocity has a positive y component
    EXPECT_GT((J * dq)[1], 0) << eps;
  }
}

TEST(CartesianPolicy, NanInGivesZeroAndFalse) {
  Robot robot = loadBundled("iiwa14");
  CartesianPolicy policy(robot.model);
  Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3), dq(7);
  for (int which = 0; which < 9; ++which) {
    Eigen::VectorXd qq = q;
    Eigen::Vector2d v(0.1, 0.2);
    if (which < 7) qq[which] = std::nan("");
    else v[which - 7] = -INFINITY;
    dq.setConstant(42);
    EXPECT_FALSE(policy.map(qq, v, dq)) << which;
    EXPECT_EQ(dq, Eigen::VectorXd::Zero(7)) << which;
  }
  dq.setConstant(42);
  EXPECT_FALSE(policy.map(q, Eigen::Vector3d(0.1, 0.2, 0.3), dq)) << "three values for an x-y policy";
  EXPECT_EQ(dq, Eigen::VectorXd::Zero(7));
  EXPECT_TRUE(policy.map(q, Eigen::Vector2d(0.1, 0.2), dq));
}

TEST(CartesianPolicy, BadConfigurationsThrow) {
  Robot robot = loadBundled("iiwa14");
  CartesianPolicyConfig c;
  c.link = "iiwa_link_42";
  EXPECT_THROW(CartesianPolicy(robot.model, c), std::invalid_argument);
  c = {};
  c.axes = {false, false, false};
  EXPECT_THROW(CartesianPolicy(robot.model, c), std::invalid_argument);
  c = {};
  c.damping_m = 0;
  EXPECT_THROW(CartesianPolicy(robot.model, c), std::invalid_argument);
  c.damping_m = std::nan("");
  EXPECT_THROW(CartesianPolicy(robot.model, c), std::invalid_argument);
}

}  // namespace
}  // namespace tangent::constraints
