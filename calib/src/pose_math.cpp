#include "tangent/calib/pose_math.hpp"

#include <Eigen/SVD>

namespace tangent::calib {

Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& M) {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1 : 1;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Eigen::Isometry3d averagePose(const std::vector<Eigen::Isometry3d>& poses) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  if (poses.empty()) return out;
  Eigen::Matrix3d sum = Eigen::Matrix3d::Zero();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  for (const auto& p : poses) {
    sum += p.linear();
    t += p.translation();
  }
  out.linear() = nearestRotation(sum);
  out.translation() = t / static_cast<double>(poses.size());
  return out;
}

}  // namespace tangent::calib
