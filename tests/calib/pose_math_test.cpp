#include "tangent/calib/pose_math.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tangent/calib/handeye.hpp"
#include "tangent/calib/synthetic.hpp"

namespace tangent::calib {
namespace {

Eigen::Isometry3d pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(angle, axis.normalized()).toRotationMatrix();
  T.translation() = t;
  return T;
}

void expectRotation(const Eigen::Matrix3d& R) {
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(PoseMath, NearestRotationKeepsARotationAndFixesAReflection) {
  const Eigen::Matrix3d R = pose(0.8, {1, 2, -1}, Eigen::Vector3d::Zero()).linear();
  EXPECT_LT((nearestRotation(R) - R).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_LT((nearestRotation(2.5 * R) - R).cwiseAbs().maxCoeff(), 1e-14);  // scale does not matter
  // a reflection has no rotation at distance 0: the result is still a proper rotation
  Eigen::Matrix3d M = R;
  M.col(2) *= -1;
  expectRotation(nearestRotation(M));
  // a slightly sheared rotation comes back to within the shear
  Eigen::Matrix3d S = R;
  S(0, 1) += 1e-4;
  const Eigen::Matrix3d back = nearestRotation(S);
  expectRotation(back);
  EXPECT_LT((back - R).cwiseAbs().maxCoeff(), 1e-4);
}

TEST(PoseMath, AverageOfOnePoseOrOfCopiesIsThatPose) {
  const Eigen::Isometry3d T = pose(1.2, {0.3, -1, 0.2}, {0.4, -0.1, 1.3});
  EXPECT_TRUE(averagePose({T}).isApprox(T, 1e-14));
  EXPECT_TRUE(averagePose({T, T, T}).isApprox(T, 1e-14));
  EXPECT_EQ(averagePose({}).matrix(), Eigen::Matrix4d::Identity());
}

TEST(PoseMath, SymmetricRotationsAverageToTheMiddleAndTranslationsToTheirMean) {
  // +-0.3 rad about one axis around a common rotation: the chordal mean is that rotation
  const Eigen::Isometry3d mid = pose(0.7, {1, 1, 0}, Eigen::Vector3d::Zero());
  const Eigen::Vector3d axis = Eigen::Vector3d(0, 0.4, 1).normalized();
  Eigen::Isometry3d a = mid, b = mid;
  a.linear() = mid.linear() * Eigen::AngleAxisd(0.3, axis).toRotationMatrix();
  b.linear() = mid.linear() * Eigen::AngleAxisd(-0.3, axis).toRotationMatrix();
  a.translation() = Eigen::Vector3d(1, 2, 3);
  b.translation() = Eigen::Vector3d(-1, 0, 5);
  const Eigen::Isometry3d m = averagePose({a, b});
  expectRotation(m.linear());
  EXPECT_LT(rotationDifferenceDeg(m, mid), 1e-10);
  EXPECT_LT((m.translation() - Eigen::Vector3d(0, 1, 4)).norm(), 1e-14);
}

TEST(PoseMath, AverageCommutesWithACommonMotionOnTheLeft) {
  std::mt19937 rng(4);
  const Eigen::Isometry3d base = pose(0.5, {0.2, 0.9, -0.3}, {0.6, 0.1, 0.8});
  std::vector<Eigen::Isometry3d> noisy;
  for (int i = 0; i < 9; ++i) noisy.push_back(perturbPose(base, 0.02, 0.005, rng));
  const Eigen::Isometry3d m = averagePose(noisy);
  // the noise averages out: closer to the truth than the noise level
  EXPECT_LT(rotationDifferenceDeg(m, base), 0.02 * 180 / M_PI);
  EXPECT_LT(translationDifferenceMm(m, base), 5.0);
  const Eigen::Isometry3d A = pose(-2.1, {1, -0.5, 0.7}, {-0.3, 2, 0.05});
  std::vector<Eigen::Isometry3d> moved;
  for (const auto& T : noisy) moved.push_back(A * T);
  EXPECT_TRUE(averagePose(moved).isApprox(A * m, 1e-12));
}

}  // namespace
}  // namespace tangent::calib
