#pragma once
// A Cartesian-velocity policy mapped to joint velocities (constraints/README.md#cartesian-policies: "a Cartesian-velocity
// policy (the air hockey policy outputs end-effector x-y velocity) is first mapped to joint
// velocity by damped least-squares IK").
//
// For the selected base-frame axes S of a point p fixed on a link, with J = S J_p(q) (d x n,
// J_p = d p_base / dq, m/rad) and the commanded velocity v (d, m/s):
//   q̇ = Jᵀ (J Jᵀ + λ² I)⁻¹ v   = argmin |J q̇ − v|² + λ² |q̇|²,
// so |q̇| <= |v| / (2λ) for every q (singular arms included) and J q̇ -> v where σ_min(J) >> λ.
// Axes not commanded (the air hockey height) are left to the constraint set. Buffers are sized at
// construction; map() allocates nothing.

#include <Eigen/Core>

#include <array>
#include <string>

#include "tangent/constraints/kinematics.hpp"

namespace tangent::constraints {

struct CartesianPolicyConfig {
  std::string link;                                          // empty: the robot's tip link
  Eigen::Vector3d point_link_m = Eigen::Vector3d::Zero();    // the controlled point, link frame
  std::array<bool, 3> axes = {true, true, false};            // base x, y, z commanded (default x-y)
  double damping_m = 1e-2;                                   // λ (m/rad); λ² = 1e-4 as the CLI used
};

class CartesianPolicy {
 public:
  // Throws std::invalid_argument for an unknown link, no axis, or a damping that is not finite > 0
  // (construction is off the control path).
  CartesianPolicy(const RobotModel& model, CartesianPolicyConfig config = {});

  int dof() const { return kin_.dof(); }
  int dim() const { return dim_; }  // commanded axes, the length of v
  const CartesianPolicyConfig& config() const { return config_; }

  // Joint velocity dq (n, rad/s) for the Cartesian velocity v (dim(), m/s) at q (n, rad). Returns
  // false and writes zeros when a size is wrong or q or v holds NaN/Inf.
  bool map(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
           Eigen::Ref<Eigen::VectorXd> dq);
  // J (dim() x n) of the last map(): d(selected axes of p_base)/dq
  Eigen::Ref<const Eigen::MatrixXd> jacobian() const { return J_sel_.topRows(dim_); }
  // the selected axes of p_base at q (dim()), for tests and tools
  Eigen::VectorXd position(const Eigen::Ref<const Eigen::VectorXd>& q);

 private:
  CartesianPolicyConfig config_;
  Kinematics kin_;
  int link_ = 0, dim_ = 0;
  std::array<int, 3> axis_ = {0, 1, 2};  // the first dim_ entries are the commanded axes
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_point_;
  Eigen::MatrixXd J_sel_;  // 3 x n; rows past dim_ stay zero
};

}  // namespace tangent::constraints
