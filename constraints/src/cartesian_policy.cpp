#include "tangent/constraints/cartesian_policy.hpp"

#include <Eigen/Cholesky>

#include <cmath>
#include <stdexcept>

namespace tangent::constraints {

CartesianPolicy::CartesianPolicy(const RobotModel& model, CartesianPolicyConfig config)
    : config_(std::move(config)), kin_(model) {
  link_ = config_.link.empty() ? model.tipLink() : model.linkIndex(config_.link);
  if (link_ < 0) throw std::invalid_argument("Cartesian policy: unknown link '" + config_.link + "'");
  for (int a = 0; a < 3; ++a)
    if (config_.axes[static_cast<std::size_t>(a)]) axis_[static_cast<std::size_t>(dim_++)] = a;
  if (dim_ == 0) throw std::invalid_argument("Cartesian policy: no commanded axis");
  if (!(std::isfinite(config_.damping_m) && config_.damping_m > 0))
    throw std::invalid_argument("Cartesian policy: damping must be finite and > 0");
  if (!config_.point_link_m.allFinite()) throw std::invalid_argument("Cartesian policy: point is not finite");
  J_point_.setZero(3, kin_.dof());
  J_sel_.setZero(3, kin_.dof());
}

bool CartesianPolicy::map(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& v,
                          Eigen::Ref<Eigen::VectorXd> dq) {
  const int n = kin_.dof();
  if (dq.size() != n) return false;
  if (q.size() != n || v.size() != dim_ || !q.allFinite() || !v.allFinite()) {
    dq.setZero();
    return false;
  }
  kin_.update(q);
  kin_.pointJacobian(link_, config_.point_link_m, J_point_);
  for (int r = 0; r < dim_; ++r) J_sel_.row(r) = J_point_.row(axis_[static_cast<std::size_t>(r)]);
  // (J Jᵀ + λ² I) y = v in a fixed 3 x 3 system: unused axes have zero rows, so their block is λ² I
  // with a zero right-hand side and contributes nothing
  const double lambda2 = config_.damping_m * config_.damping_m;
  Eigen::Matrix3d A;
  A.noalias() = J_sel_ * J_sel_.transpose();
  A.diagonal().array() += lambda2;
  Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
  rhs.head(dim_) = v;
  const Eigen::Vector3d y = A.ldlt().solve(rhs);
  dq.noalias() = J_sel_.transpose() * y;
  if (!dq.allFinite()) {  // cannot happen for finite q, v (A >= λ² I); the last line of defence
    dq.setZero();
    return false;
  }
  return true;
}

Eigen::VectorXd CartesianPolicy::position(const Eigen::Ref<const Eigen::VectorXd>& q) {
  kin_.update(q);
  const Eigen::Vector3d p = kin_.pointInBase(link_, config_.point_link_m);
  Eigen::VectorXd out(dim_);
  for (int r = 0; r < dim_; ++r) out[r] = p[axis_[static_cast<std::size_t>(r)]];
  return out;
}

}  // namespace tangent::constraints
