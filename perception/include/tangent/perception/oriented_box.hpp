#pragma once
// Minimum-volume oriented bounding boxes around an object's fused points (base frame, metres).
//
// fitBox is the box the safety filter keeps the robot out of, so two properties are guaranteed
// rather than hoped for:
//  * containment: every input point lies inside the returned box (the final extents are always
//    measured over all input points along the chosen axes, whatever the search did);
//  * a valid pose: R_base_box is orthonormal with det +1, columns ordered and signed to be the
//    closest such matrix to a reference rotation (identity, or the previous frame's box), so the
//    box does not flip between frames (canonicalizeAxes).
// Near-optimality (kMinVolume): 3D convex hull; candidate orientations from hull face normals and
// the covariance axes, each completed by the exact 2D minimum-area rectangle (rotating calipers)
// of the projection onto the plane perpendicular to it; then local refinement on SO(3): exact
// 1D optimisation about each box axis (again a 2D minimum rectangle) alternated with a pattern
// search over small rotations. Tested against a brute-force SO(3) sampling oracle.

#include <Eigen/Core>

#include <array>

#include "tangent/core/diagnostic.hpp"

namespace tangent::perception {

struct OrientedBox {
  Eigen::Vector3d center_base = Eigen::Vector3d::Zero();     // metres, base frame
  Eigen::Matrix3d R_base_box = Eigen::Matrix3d::Identity();  // columns = box axes, orthonormal, det +1
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();          // full edge lengths along the columns

  double volume() const;  // m^3
  // |R^T (p - c)|_i <= size_i / 2 + tolerance_m on every axis
  bool contains(const Eigen::Vector3d& p_base, double tolerance_m = 1e-9) const;
  // corner k has sign (bit0 ? + : -) along column 0, bit1 along column 1, bit2 along column 2
  std::array<Eigen::Vector3d, 8> corners() const;
};

enum class BoxMethod {
  kMinVolume,       // minimum volume over all orientations (SO(3))
  kGravityAligned,  // rotation only about up_base: one axis is the table normal
  kPca,             // covariance eigenvectors (the baseline)
};

const char* toString(BoxMethod method);  // "min_volume", "gravity_aligned", "pca"

struct BoxFitOptions {
  BoxMethod method = BoxMethod::kMinVolume;
  // gravity-aligned mode: rotation only about this axis (the table normal); need not be unit length
  Eigen::Vector3d up_base = Eigen::Vector3d::UnitZ();
  double min_thickness_m = 0.005;  // every edge at least this long (grown symmetrically about the centre)
  double margin_m = 0.0;           // added to every side after fitting: each size grows by 2 * margin_m
  // the axes are permuted / sign-flipped to be closest to this rotation (pass the previous frame's
  // box rotation to keep the labelling stable over time); must be a rotation
  Eigen::Matrix3d R_reference_base = Eigen::Matrix3d::Identity();
};

// points_base: 3xN, base frame. Empty input, a non-finite point or invalid options -> error
// (key "points_base[i]" / "options.<field>"). Every input point lies inside the result.
Result<OrientedBox> fitBox(const Eigen::Ref<const Eigen::Matrix3Xd>& points_base,
                           const BoxFitOptions& options = {});

// The baseline: axes = covariance eigenvectors, exact extents along them, no thickness or margin,
// canonicalized against the identity. Empty or non-finite input gives a zero box at the origin
// (fitBox is the checked entry point).
OrientedBox pcaBox(const Eigen::Ref<const Eigen::Matrix3Xd>& points_base);

// Stable axes: permute and sign-flip the columns (with the sizes; volume-preserving, det stays +1)
// so that R_base_box is as close as possible (Frobenius) to R_reference. Idempotent: the current
// labelling is kept unless another one is strictly closer.
void canonicalizeAxes(OrientedBox* box, const Eigen::Matrix3d& R_reference = Eigen::Matrix3d::Identity());

}  // namespace tangent::perception
