#pragma once
// Sphere covers of link meshes.
//
// The guarantee, and how it is established: the mesh is subdivided until no triangle edge is
// longer than `max_edge_m`, and every (sub)triangle is assigned to one sphere that contains its
// three vertices. A sphere is convex, so it then contains the whole triangle; the union of the
// spheres therefore contains every point of the surface exactly, with no sampling gap, open
// edges and all (the mesh need not be watertight). Radii are rounded up, never down. The
// tolerance bounds what an independent check (dense random surface samples) may find outside.
//
// Tightness: for a given count, spheres start from k-means clusters along the link and are
// re-optimised by moving triangles to the sphere that holds them deepest and shrinking every
// sphere to the minimum enclosing ball of what it holds (sum of r^3 never increases). Counts are
// shared out over the links greedily by the largest drop in union volume.

#include <functional>
#include <string>
#include <vector>

#include "tangent/constraints/mesh.hpp"
#include "tangent/constraints/sphere_cover.hpp"

namespace tangent::constraints {

struct SphereFitOptions {
  std::vector<std::string> links;  // empty: every link with geometry
  int max_spheres_per_link = 12;
  int max_spheres_total = 64;
  double tolerance_m = 0.001;
  double max_edge_m = 0.01;    // subdivision edge length (finer barely tightens, see the note)
  double voxel_m = 0.0015;     // grid for union volumes (reporting and count allocation)
  std::function<void(int done, int total, const std::string& link)> progress;  // optional
};

using LinkFitStats = LinkCoverStats;

// Minimum enclosing ball of points (Welzl / Gärtner move-to-front, exact up to rounding).
Sphere minimumEnclosingBall(const std::vector<Eigen::Vector3d>& points);

// Cover one mesh with at most `count` spheres (fewer when some would be empty).
std::vector<Sphere> fitMesh(const TriangleMesh& mesh, int count, double max_edge_m);
// The covers with 1, 2, ..., max_count spheres (each built from the one before and a fresh start).
std::vector<std::vector<Sphere>> fitMeshSeries(const TriangleMesh& mesh, int max_count, double max_edge_m);

// Volume of a union of spheres on a voxel grid (voxel centres inside any sphere).
double unionVolume(const std::vector<Sphere>& spheres, double voxel_m);

// Independent check: seeded area-weighted surface samples (about one per mm^2, at least
// `min_samples`) plus all vertices.
void checkCover(const TriangleMesh& mesh, const std::vector<Sphere>& spheres, double tolerance_m,
                LinkFitStats* stats, int min_samples = 20000);

struct RobotFit {
  SphereCover cover;
  std::vector<LinkFitStats> stats;
  std::vector<std::string> warnings;
};

// Score an existing cover (ours, or one read from elsewhere) against `model`'s link meshes with
// the same check and volumes as a fit; links of the cover that the model lacks are errors.
Result<std::vector<LinkCoverStats>> scoreCover(const RobotModel& model, const SphereCover& cover,
                                               const SphereFitOptions& options);

// The spheres of a URDF's <collision><sphere> elements (e.g. Drake's hand-made iiwa sets), as a
// cover in each link's frame.
Result<SphereCover> coverFromUrdfSpheres(const std::string& urdf_path);

// Every selected link of `model`; errors name the link and mesh path.
Result<RobotFit> fitRobot(const RobotModel& model, const SphereFitOptions& options);

}  // namespace tangent::constraints
