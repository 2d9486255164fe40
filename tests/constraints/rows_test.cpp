// Every row type: values and analytic Jacobians against finite differences (the shared helper),
// the box signed distance against a brute-force reference, and the drift of moving boxes.
#include "tangent/constraints/rows.hpp"

#include <gtest/gtest.h>

#include <random>

#include "../common/jacobian_check.hpp"
#include "tangent/constraints/robot_config.hpp"

namespace tangent::constraints {
namespace {

std::string bundled(const std::string& robot) { return std::string(TANGENT_SOURCE_DIR) + "/data/robots/" + robot + "/"; }

struct Fixture {
  RobotModel model;
  SphereCover cover;
};

Fixture load(const std::string& robot) {
  const auto config = readRobotConfig(bundled(robot) + robot + ".yaml");
  EXPECT_TRUE(config.ok()) << config.message();
  auto model = RobotModel::load(*config);
  auto cover = readSphereCover(config->resolve(config->spheres));
  EXPECT_TRUE(model.ok() && cover.ok());
  return {std::move(model).value(), std::move(cover).value()};
}

ConstraintSet tabletop() {
  ConstraintSet s;
  s.margin_m = 0.02;
  s.workspace = Workspace{Eigen::Vector3d(-0.5, -0.8, -0.1), Eigen::Vector3d(1.0, 0.8, 1.3)};
  s.planes.push_back({"table", Eigen::Vector3d::UnitZ(), 0.0});
  Box b;
  b.name = "crate";
  b.center_m = Eigen::Vector3d(0.5, 0.2, 0.1);
  b.R_base_box = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 0.3, 1).normalized()).toRotationMatrix();
  b.size_m = Eigen::Vector3d(0.2, 0.1, 0.3);
  b.velocity_mps = Eigen::Vector3d(0.1, -0.2, 0.05);
  b.angular_velocity_radps = Eigen::Vector3d(0.3, 0.1, -0.5);
  s.boxes.push_back(b);
  return s;
}

TEST(BoxSignedDistance, MatchesBruteForceInsideAndOutside) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.4, 0.4);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d c(0.1, -0.2, 0.3), size(0.3, 0.2, 0.1);
  for (int i = 0; i < 2000; ++i) {
    const Eigen::Vector3d x = c + Eigen::Vector3d(u(rng), u(rng), u(rng));
    Eigen::Vector3d grad;
    const double sd = boxSignedDistance(x, c, R, size, &grad);
    // brute force: distance to the nearest point of a dense sampling of the box surface
    const Eigen::Vector3d p = R.transpose() * (x - c);
    const Eigen::Vector3d h = size / 2;
    const bool inside = (p.cwiseAbs().array() <= h.array()).all();
    double best = 1e9;
    const int N = 40;
    for (int f = 0; f < 6; ++f)
      for (int a = 0; a <= N; ++a)
        for (int b = 0; b <= N; ++b) {
          Eigen::Vector3d q;
          const int axis = f / 2;
          q[axis] = f % 2 ? h[axis] : -h[axis];
          q[(axis + 1) % 3] = -h[(axis + 1) % 3] + 2 * h[(axis + 1) % 3] * a / N;
          q[(axis + 2) % 3] = -h[(axis + 2) % 3] + 2 * h[(axis + 2) % 3] * b / N;
          best = std::min(best, (q - p).norm());
        }
    EXPECT_NEAR(std::abs(sd), best, 0.3 * 2 * h.maxCoeff() / N) << i;
    EXPECT_EQ(sd < 0, inside) << i;
    EXPECT_NEAR(grad.norm(), 1, 1e-12);
  }
}

TEST(Rows, EveryRowTypeMatchesFiniteDifferences) {
  for (const char* robot : {"fr3", "iiwa14"}) {
    Fixture f = load(robot);
    RowSetOptions options;
    options.joint_margin_rad = 0.05;
    const std::string a = std::string(robot) == "fr3" ? "fr3_link1" : "iiwa_link_1";
    const std::string b = std::string(robot) == "fr3" ? "fr3_link5" : "iiwa_link_5";
    const std::string ee = std::string(robot) == "fr3" ? "fr3_hand" : "iiwa_link_7";
    options.self_collision_pairs = {{a, b}};
    options.link_points = {{"ee height max", ee, Eigen::Vector3d(0, 0, 0.1), 2, 0.3, true},
                           {"ee x min", ee, Eigen::Vector3d(0, 0, 0.1), 0, 0.2, false}};
    auto rows = RowSet::build(f.model, f.cover, tabletop(), options);
    ASSERT_TRUE(rows.ok()) << rows.message();
    RowSet& rs = rows.value();
    const int m = rs.rows(), n = rs.dof();
    std::set<RowType> seen;
    for (const auto& info : rs.info()) seen.insert(info.type);
    EXPECT_EQ(seen.size(), 6u) << "all six row types";
    std::mt19937 rng(3);
    for (int trial = 0; trial < 20; ++trial) {
      Eigen::VectorXd q(n);
      for (int j = 0; j < n; ++j) {
        const auto& lim = f.model.limits()[static_cast<std::size_t>(j)];
        q[j] = std::uniform_real_distribution<double>(lim.lower + 0.1, lim.upper - 0.1)(rng);
      }
      Eigen::VectorXd k(m), psi(m);
      Eigen::MatrixXd J(m, n);
      rs.evaluate(q, k, J, psi);
      auto fk = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
        Eigen::VectorXd kk(m), pp(m);
        Eigen::MatrixXd JJ(m, n);
        rs.evaluate(x, kk, JJ, pp);
        return kk;
      };
      // box rows have kinks (edges, medial planes) where the gradient jumps; at h = 1e-7 a random
      // configuration straddles one with negligible probability
      const Eigen::MatrixXd Jc = J;
      EXPECT_TRUE(tangent::testing::jacobianMatchesFiniteDifferences(fk, Jc, q, 1e-7, 1e-5)) << robot << " trial " << trial;
      EXPECT_TRUE(k.allFinite() && psi.allFinite());
    }
  }
}

TEST(Rows, MovingBoxDriftIsTheTimeDerivative) {
  Fixture f = load("fr3");
  const ConstraintSet scene = tabletop();
  auto rows = RowSet::build(f.model, f.cover, scene, {});
  ASSERT_TRUE(rows.ok());
  const int m = rows->rows(), n = rows->dof();
  Eigen::VectorXd q(n);
  q << 0, -0.5, 0, -2.0, 0, 1.8, 0.7;
  Eigen::VectorXd k0(m), k1(m), psi(m), unused(m);
  Eigen::MatrixXd J(m, n);
  rows.value().evaluate(q, k0, J, psi);
  // move the box by dt along its velocity and rotate it by ω dt about its centre
  const double dt = 1e-6;
  ConstraintSet moved = scene;
  Box& b = moved.boxes[0];
  b.center_m += dt * b.velocity_mps;
  b.R_base_box = Eigen::AngleAxisd(dt * b.angular_velocity_radps.norm(), b.angular_velocity_radps.normalized()) * b.R_base_box;
  auto rows1 = RowSet::build(f.model, f.cover, moved, {});
  rows1.value().evaluate(q, k1, J, unused);
  for (int i = 0; i < m; ++i) {
    if (rows->type(i) != RowType::kBox) continue;
    EXPECT_NEAR((k1[i] - k0[i]) / dt, psi[i], 1e-4) << i;
  }
}

TEST(Rows, BadOptionsAreRefused) {
  Fixture f = load("fr3");
  RowSetOptions o;
  o.scene_links = {"fr3_link42"};
  EXPECT_FALSE(RowSet::build(f.model, f.cover, tabletop(), o).ok());
  o = {};
  o.joint_margin_rad = 5;
  EXPECT_FALSE(RowSet::build(f.model, f.cover, tabletop(), o).ok());
  o = {};
  o.self_collision_pairs = {{"fr3_link1", "nothing"}};
  EXPECT_FALSE(RowSet::build(f.model, f.cover, tabletop(), o).ok());
}

}  // namespace
}  // namespace tangent::constraints
