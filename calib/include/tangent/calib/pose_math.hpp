#pragma once
// Averaging rigid poses: several estimates of one pose (a board pose from several views, a
// camera pose from several shared frames) combined into one. Used by hand-eye and multi-camera
// calibration.

#include <Eigen/Geometry>

#include <vector>

namespace tangent::calib {

// The rotation nearest to M in the Frobenius norm (polar decomposition by SVD, with the sign of
// the smallest singular direction flipped when needed so the determinant is +1).
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& M);

// Chordal L2 mean of the rotations (the rotation nearest to their sum) and arithmetic mean of the
// translations. Exact for identical poses, and commutes with a common rigid motion applied on the
// left. An empty list gives the identity.
Eigen::Isometry3d averagePose(const std::vector<Eigen::Isometry3d>& poses);

}  // namespace tangent::calib
