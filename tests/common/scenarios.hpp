#pragma once
// Shared test scenarios for the filter: the bundled robots, the paper's presets, adversarial
// policies, and random safe starts. Seeded; header-only so each test binary can use it.
#include <Eigen/Dense>

#include <random>
#include <string>

#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/constraints/filter_config.hpp"
#include "tangent/constraints/robot_config.hpp"

namespace tangent::testing {

using namespace tangent::constraints;

struct Robot {
  RobotConfig config;
  RobotModel model;
  SphereCover cover;
};

inline Robot loadBundled(const std::string& name) {
  const std::string dir = std::string(TANGENT_SOURCE_DIR) + "/data/robots/" + name + "/";
  auto config = readRobotConfig(dir + name + ".yaml");
  auto model = RobotModel::load(config.value());
  auto cover = readSphereCover(config->resolve(config->spheres));
  return {std::move(config).value(), std::move(model).value(), std::move(cover).value()};
}

inline Eigen::VectorXd velocityLimits(const RobotModel& m) {
  Eigen::VectorXd v(m.dof());
  for (int j = 0; j < m.dof(); ++j) v[j] = m.limits()[static_cast<std::size_t>(j)].velocity;
  return v;
}

// the shipped presets (data/filters), the single source of the parameters the tests prove
inline FilterConfig pickPreset(const RobotModel& m) {
  return makeConfig(readFilterFile(std::string(TANGENT_SOURCE_DIR) + "/data/filters/pick_fr3.yaml").value(), m);
}
inline FilterConfig airHockeyPreset(const RobotModel& m) {
  return makeConfig(readFilterFile(std::string(TANGENT_SOURCE_DIR) + "/data/filters/air_hockey_iiwa14.yaml").value(), m);
}

// the air hockey rows: end-effector height two-sided, x_low, y bounds, wrist and elbow height
inline RowSetOptions airHockeyRows() {
  RowSetOptions o;
  o.scene_links = {"iiwa_link_7"};
  o.link_points = {{"ee z_low", "iiwa_link_ee", Eigen::Vector3d::Zero(), 2, 0.15, false},
                   {"ee z_high", "iiwa_link_ee", Eigen::Vector3d::Zero(), 2, 0.35, true},
                   {"ee x_low", "iiwa_link_ee", Eigen::Vector3d::Zero(), 0, 0.35, false},
                   {"ee y_low", "iiwa_link_ee", Eigen::Vector3d::Zero(), 1, -0.45, false},
                   {"ee y_high", "iiwa_link_ee", Eigen::Vector3d::Zero(), 1, 0.45, true},
                   {"wrist z_low", "iiwa_link_6", Eigen::Vector3d::Zero(), 2, 0.25, false},
                   {"elbow z_low", "iiwa_link_4", Eigen::Vector3d::Zero(), 2, 0.3, false}};
  return o;
}

inline ConstraintSet tableWithBoxes(std::mt19937& rng, int boxes) {
  ConstraintSet s;
  s.margin_m = 0.02;
  s.workspace = Workspace{Eigen::Vector3d(-0.6, -0.9, -0.2), Eigen::Vector3d(1.1, 0.9, 1.4)};
  s.planes.push_back({"table", Eigen::Vector3d::UnitZ(), 0.0});
  std::uniform_real_distribution<double> u(0, 1);
  for (int b = 0; b < boxes; ++b) {
    Box box;
    box.name = "box_" + std::to_string(b);
    const double angle = -1.2 + 2.4 * u(rng), radius = 0.4 + 0.3 * u(rng);
    box.size_m = Eigen::Vector3d(0.05 + 0.15 * u(rng), 0.05 + 0.15 * u(rng), 0.05 + 0.25 * u(rng));
    box.center_m = Eigen::Vector3d(radius * std::cos(angle), radius * std::sin(angle), box.size_m.z() / 2);
    box.R_base_box = Eigen::AngleAxisd(3 * u(rng), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    s.boxes.push_back(box);
  }
  return s;
}

// a configuration inside the limits with every row at least `clearance` from its boundary
inline bool randomSafeStart(RowSet& rows, const RobotModel& m, std::mt19937& rng, double clearance,
                            Eigen::VectorXd* q, int attempts = 2000) {
  const int n = m.dof(), r = rows.rows();
  Eigen::VectorXd k(r), psi(r);
  Eigen::MatrixXd J(r, n);
  for (int a = 0; a < attempts; ++a) {
    q->resize(n);
    for (int j = 0; j < n; ++j) {
      const auto& lim = m.limits()[static_cast<std::size_t>(j)];
      (*q)[j] = std::uniform_real_distribution<double>(lim.lower, lim.upper)(rng);
    }
    rows.evaluate(*q, k, J, psi);
    if (k.maxCoeff() < -clearance) return true;
  }
  return false;
}

enum class Policy { kRandom, kIntoTable, kIntoBox, kAlongLimits, kOscillate };

// joint velocity of an adversarial policy at step `step` (rad/s)
inline Eigen::VectorXd adversary(Policy p, const RobotModel& m, Kinematics& kin, const Eigen::VectorXd& q,
                                 const ConstraintSet& scene, int step, std::mt19937& rng, const Eigen::VectorXd& v_max,
                                 Eigen::VectorXd* held) {
  const int n = m.dof();
  std::uniform_real_distribution<double> u(-1, 1);
  auto toward = [&](const Eigen::Vector3d& target) {
    kin.update(q);
    const int tip = m.tipLink();
    Eigen::Matrix<double, 3, Eigen::Dynamic> J(3, n);
    kin.pointJacobian(tip, Eigen::Vector3d::Zero(), J);
    const Eigen::Vector3d e = target - kin.T_base_link(tip).translation();
    // damped least squares, then as fast as the limits allow
    const Eigen::VectorXd dq = J.transpose() * (J * J.transpose() + 1e-4 * Eigen::Matrix3d::Identity()).ldlt().solve(e);
    const double scale = (dq.cwiseAbs().cwiseQuotient(v_max)).maxCoeff();
    return Eigen::VectorXd(scale > 0 ? Eigen::VectorXd(dq / scale) : Eigen::VectorXd(dq));
  };
  switch (p) {
    case Policy::kRandom:
      if (step % 8 == 0) {
        for (int j = 0; j < n; ++j) (*held)[j] = u(rng) * v_max[j];
      }
      return *held;
    case Policy::kIntoTable: {
      kin.update(q);
      Eigen::Vector3d target = kin.T_base_link(m.tipLink()).translation();
      target.z() = -0.5;
      return toward(target);
    }
    case Policy::kIntoBox:
      return toward(scene.boxes.empty() ? Eigen::Vector3d(0.5, 0, 0) : scene.boxes[static_cast<std::size_t>(step / 100) % scene.boxes.size()].center_m);
    case Policy::kAlongLimits: {
      Eigen::VectorXd dq(n);
      for (int j = 0; j < n; ++j) dq[j] = ((j + step / 60) % 2 ? 1 : -1) * v_max[j];
      return dq;
    }
    case Policy::kOscillate:
      return (step % 2 ? 1.0 : -1.0) * v_max;
  }
  return Eigen::VectorXd::Zero(n);
}

}  // namespace tangent::testing
