#pragma once
// Forward kinematics of every link and positional Jacobians of points on links. All buffers are
// sized at construction: update() and pointJacobian() allocate nothing.

#include <Eigen/Geometry>

#include <vector>

#include "tangent/constraints/robot_model.hpp"

namespace tangent::constraints {

class Kinematics {
 public:
  explicit Kinematics(const RobotModel& model);

  int dof() const { return dof_; }
  // Poses of every link in the base frame for joint positions q (size dof). No checks: the
  // caller validates q once (RobotModel::checkConfiguration); the filter rejects NaN upstream.
  void update(const Eigen::Ref<const Eigen::VectorXd>& q);

  const Eigen::Isometry3d& T_base_link(int link) const { return T_base_link_[static_cast<std::size_t>(link)]; }
  Eigen::Vector3d pointInBase(int link, const Eigen::Vector3d& p_link) const {
    return T_base_link(link) * p_link;
  }
  // J_point_q (3 x dof) = d(p_base)/dq for the point p_link fixed on `link`, at the last update().
  void pointJacobian(int link, const Eigen::Vector3d& p_link,
                     Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> J_point_q) const;

 private:
  struct Node {
    int parent;
    JointType type;
    Eigen::Isometry3d T_parent_joint;
    Eigen::Vector3d axis;
    int q_index;
    double held_value;
    std::vector<int> moving;  // links (on the path to the base) whose joint is a q_index, incl. self
  };
  int dof_ = 0;
  std::vector<Node> nodes_;
  std::vector<Eigen::Isometry3d> T_base_link_;
};

}  // namespace tangent::constraints
