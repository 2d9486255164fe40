#include "tangent/constraints/kinematics.hpp"

namespace tangent::constraints {
namespace {
Eigen::Isometry3d jointMotion(JointType type, const Eigen::Vector3d& axis, double value) {
  Eigen::Isometry3d M = Eigen::Isometry3d::Identity();
  if (type == JointType::kRevolute || type == JointType::kContinuous) {
    M.linear() = Eigen::AngleAxisd(value, axis).toRotationMatrix();
  } else if (type == JointType::kPrismatic) {
    M.translation() = value * axis;
  }
  return M;
}
}  // namespace

Kinematics::Kinematics(const RobotModel& model) : dof_(model.dof()) {
  const auto& links = model.links();
  nodes_.reserve(links.size());
  for (std::size_t i = 0; i < links.size(); ++i) {
    const Link& l = links[i];
    Node n{l.parent, l.joint_type, l.T_parent_joint, l.axis, l.q_index, l.held_value, {}};
    for (int k = static_cast<int>(i); k >= 0; k = links[static_cast<std::size_t>(k)].parent)
      if (links[static_cast<std::size_t>(k)].q_index >= 0) n.moving.push_back(k);
    nodes_.push_back(std::move(n));
  }
  T_base_link_.assign(links.size(), Eigen::Isometry3d::Identity());
  update(Eigen::VectorXd::Zero(dof_));
}

void Kinematics::update(const Eigen::Ref<const Eigen::VectorXd>& q) {
  // parents precede children in RobotModel::links(), so one forward pass suffices
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const Node& n = nodes_[i];
    if (n.parent < 0) {
      T_base_link_[i].setIdentity();
      continue;
    }
    const double value = n.q_index >= 0 ? q[n.q_index] : n.held_value;
    T_base_link_[i] = T_base_link_[static_cast<std::size_t>(n.parent)] * n.T_parent_joint *
                      jointMotion(n.type, n.axis, value);
  }
}

void Kinematics::pointJacobian(int link, const Eigen::Vector3d& p_link,
                               Eigen::Ref<Eigen::Matrix<double, 3, Eigen::Dynamic>> J_point_q) const {
  J_point_q.setZero();
  const Eigen::Vector3d p = T_base_link(link) * p_link;
  for (int k : nodes_[static_cast<std::size_t>(link)].moving) {
    const Node& n = nodes_[static_cast<std::size_t>(k)];
    // the joint frame is the child link frame: its axis and origin in the base frame
    const Eigen::Vector3d axis_base = T_base_link(k).linear() * n.axis;
    if (n.type == JointType::kPrismatic) {
      J_point_q.col(n.q_index) = axis_base;
    } else {
      J_point_q.col(n.q_index) = axis_base.cross(p - T_base_link(k).translation());
    }
  }
}

}  // namespace tangent::constraints
