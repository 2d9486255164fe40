#pragma once
// Triangle meshes of robot links, loaded through assimp (STL, OBJ, DAE, glTF/GLB, ...) or made
// from URDF primitives, expressed in the link frame (URDF origin and scale applied).

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"
#include "tangent/constraints/robot_model.hpp"

namespace tangent::constraints {

struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;

  void append(const TriangleMesh& other, const Eigen::Isometry3d& T = Eigen::Isometry3d::Identity());
  double area() const;
  // |sum of signed tetrahedra|: exact for closed meshes, an estimate for meshes with holes
  double volume() const;
  // edges used by one triangle only (0 for a watertight mesh); vertices merged within 1e-9 m
  int openEdges() const;
  Eigen::AlignedBox3d bounds() const;
};

// Any format assimp reads; node transforms are applied, triangles only (points and lines are
// dropped). An unreadable, empty or non-finite mesh is an error naming the file.
Result<TriangleMesh> loadMesh(const std::string& path);

// Box, cylinder (32 segments, circumscribed so it contains the true cylinder) or sphere
// (circumscribed icosphere), in the geometry frame.
TriangleMesh primitiveMesh(const LinkGeometry& geometry);

// All collision geometry of a link (visual where it has none) in the link frame. `warnings`
// receives e.g. the millimetre check (a link larger than 2 m).
Result<TriangleMesh> linkMesh(const Link& link, std::vector<std::string>* warnings);

}  // namespace tangent::constraints
