#pragma once
// Sphere covers of robot links (constraints/README.md#sphere-cover): spheres in each link's frame whose
// union contains the link's mesh surface up to `tolerance_m`, on the conservative side.

#include <Eigen/Core>

#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::constraints {

struct Sphere {
  Eigen::Vector3d center_link_m = Eigen::Vector3d::Zero();  // in the link frame
  double radius_m = 0.0;
};

struct LinkSpheres {
  std::string link;
  std::vector<Sphere> spheres;
};

// How well a link is covered (written under `source:` by the sphere tool).
struct LinkCoverStats {
  std::string link;
  int spheres = 0;
  int triangles = 0;
  int open_edges = 0;
  double coverage = 0;   // fraction of check samples inside the union (up to the tolerance)
  double max_gap_m = 0;  // largest distance of a check sample outside the union (<= 0: inside)
  double union_volume_m3 = 0;
  double mesh_volume_m3 = 0;
  double excess_ratio() const { return mesh_volume_m3 > 0 ? union_volume_m3 / mesh_volume_m3 : 0; }
};

struct SphereCover {
  std::string robot;
  std::string source_urdf;
  std::string source_meshes;  // "collision" or "visual"
  double tolerance_m = 0.0;
  std::vector<LinkSpheres> links;
  std::vector<LinkCoverStats> stats;  // optional, per link

  std::size_t sphereCount() const;
  const LinkSpheres* find(const std::string& link) const;  // nullptr when absent
};

inline constexpr const char* kSphereCoverFormat = "tangent/spheres";
inline constexpr int kSphereCoverVersion = 1;

Result<SphereCover> parseSphereCover(const std::string& text, const std::string& filename);
Result<SphereCover> readSphereCover(const std::string& path);
std::string writeSphereCover(const SphereCover& cover);
Diagnostics saveSphereCover(const SphereCover& cover, const std::string& path);

}  // namespace tangent::constraints
