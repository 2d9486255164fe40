#include "tangent/constraints/snapshot.hpp"

#include <Eigen/LU>

#include <cmath>

namespace tangent::constraints {

const char* toString(SnapshotProblem problem) {
  switch (problem) {
    case SnapshotProblem::kOk: return "ok";
    case SnapshotProblem::kCapacity: return "wrong box count";
    case SnapshotProblem::kNotFinite: return "not finite";
    case SnapshotProblem::kNegativeSize: return "negative size";
    case SnapshotProblem::kNotARotation: return "not a rotation";
  }
  return "?";
}

SnapshotProblem check(const LiveBox& box) {
  if (!box.active) return SnapshotProblem::kOk;
  if (!box.center_m.allFinite() || !box.R_base_box.allFinite() || !box.size_m.allFinite() ||
      !box.velocity_mps.allFinite() || !box.angular_velocity_radps.allFinite())
    return SnapshotProblem::kNotFinite;
  if ((box.size_m.array() < 0).any()) return SnapshotProblem::kNegativeSize;
  // the signed distance assumes orthonormal axes: a skewed or mirrored R would place the box wrong
  if (!((box.R_base_box.transpose() * box.R_base_box - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() <= 1e-6) ||
      !(box.R_base_box.determinant() > 0))
    return SnapshotProblem::kNotARotation;
  return SnapshotProblem::kOk;
}

}  // namespace tangent::constraints
