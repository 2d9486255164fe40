#pragma once
// Ray casting against the shapes of a synthetic table scene, their true oriented boxes and
// area-uniform samples of their true surfaces (the ground truth of the accuracy tests).
// Every shape lives in its own object frame; T_base_object places it in the robot base frame.
//   box:      centred on the origin, full edge lengths size_m along x, y, z
//   cylinder: axis = object z, centred on the origin, capped at z = +-height_m / 2
//   sphere:   centred on the origin
//   mesh:     vertices as loaded and scaled (the file's own origin)

#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tangent/constraints/mesh.hpp"
#include "tangent/perception/scene_description.hpp"

namespace tangent::render {

// origin + t * direction; direction need not be unit length, so t is in units of it. The
// renderer uses direction = R_base_camera * (x, y, 1), which makes t the depth along the optical
// axis, as depth cameras report it.
struct Ray {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitZ();
};

struct Hit {
  double t = std::numeric_limits<double>::infinity();
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // unit, facing against the ray
};

// The nearest hit with t > t_min, in the frame the ray is given in (the shape's own frame).
std::optional<Hit> intersectBox(const Eigen::Vector3d& half_extents_m, const Ray& ray, double t_min = 0.0);
std::optional<Hit> intersectCylinder(double radius_m, double half_height_m, const Ray& ray, double t_min = 0.0);
std::optional<Hit> intersectSphere(double radius_m, const Ray& ray, double t_min = 0.0);
// Möller–Trumbore, both faces (meshes need not be consistently oriented)
std::optional<Hit> intersectTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                     const Ray& ray, double t_min = 0.0);

// A triangle mesh with a bounding-volume hierarchy (median split, leaves of <= 4 triangles), so
// a ray costs O(log n) triangle tests instead of n.
class MeshBvh {
 public:
  explicit MeshBvh(constraints::TriangleMesh mesh);
  std::optional<Hit> intersect(const Ray& ray, double t_min = 0.0) const;
  const constraints::TriangleMesh& mesh() const { return mesh_; }
  int nodeCount() const { return static_cast<int>(nodes_.size()); }

 private:
  static constexpr int kMaxDepth = 48;
  struct Node {
    Eigen::AlignedBox3d bounds;
    int first = 0;  // leaf: first index into order_
    int count = 0;  // leaf: triangle count; 0 for inner nodes
    int left = 0, right = 0;  // inner nodes: children
  };
  int build(int first, int count, int depth);
  constraints::TriangleMesh mesh_;
  std::vector<int> order_;
  std::vector<Node> nodes_;
};

// An oriented box: centre and axes in the base frame, full edge lengths.
struct TrueBox {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_base_box = Eigen::Matrix3d::Identity();  // columns are the box axes, det +1
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();

  double volume() const { return size_m.prod(); }
  // true when p_base is inside the box grown by tolerance_m on every side
  bool contains(const Eigen::Vector3d& p_base, double tolerance_m = 0.0) const;
};

// Intersection over union of two oriented boxes: the overlap is integrated exactly along each
// grid line through the smaller box (a segment clipped by the other box's six slabs), on a
// samples x samples grid of lines, so the error is that of a 2-D midpoint rule.
double boxIoU(const TrueBox& a, const TrueBox& b, int samples = 64);
// separating-axis test (15 axes): true when the closed boxes share a point
bool boxesOverlap(const TrueBox& a, const TrueBox& b);

enum class Shape { kBox, kCylinder, kSphere, kMesh };
const char* toString(Shape shape);

// How an object answers a depth camera (the mask always holds the nearest object, whatever it is
// made of; RGB and depth follow the material). Every random choice is a hash of the spec seed, the
// camera, the pixel and the object (tools/render/src/render.cpp), so renders stay reproducible.
//   opaque:      the surface's own depth (what every shape did before materials existed)
//   transparent: glass: depth passes through to the next surface behind it (another object, the
//                table, the floor); where the ray meets the object at a grazing angle
//                (|normal . ray| < rim_cos_max) it returns the object's own depth with
//                rim_probability (sparse returns on the rim); RGB: the background tinted by
//                the object's colour with weight `tint`
//   dark:        absorbs the projector's light: no depth (0) on its visible pixels, except a share
//                dark_returns of them (random) that read the true depth
//   specular:    a share specular_share of its visible pixels (random) reads a depth far behind
//                the true surface, true + uniform [specular_behind_min_m, specular_behind_max_m],
//                along the same ray; the rest read the true depth
enum class Material { kOpaque, kTransparent, kDark, kSpecular };
const char* toString(Material material);

struct MaterialModel {
  Material type = Material::kOpaque;
  double rim_cos_max = 0.3;        // transparent
  double rim_probability = 0.3;    // transparent
  double tint = 0.3;               // transparent, RGB only
  double dark_returns = 0.0;       // dark
  double specular_share = 0.3;     // specular
  double specular_behind_min_m = 0.1;
  double specular_behind_max_m = 1.0;

  bool operator==(const MaterialModel& o) const {
    return type == o.type && rim_cos_max == o.rim_cos_max && rim_probability == o.rim_probability && tint == o.tint &&
           dark_returns == o.dark_returns && specular_share == o.specular_share &&
           specular_behind_min_m == o.specular_behind_min_m && specular_behind_max_m == o.specular_behind_max_m;
  }
  bool operator!=(const MaterialModel& o) const { return !(*this == o); }
};

struct RenderObject {
  long long id = 0;  // instance id in the masks (1..255 for palette masks)
  std::string name;
  perception::ObjectRole role = perception::ObjectRole::kObstacle;
  double margin_m = 0.0;
  Shape shape = Shape::kBox;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // box: full edges
  double radius_m = 0.0;                              // cylinder, sphere
  double height_m = 0.0;                              // cylinder
  std::string mesh_file;                              // mesh: as written (relative to its YAML file)
  double mesh_scale = 1.0;                            // mesh: applied to the file's vertices
  std::shared_ptr<const MeshBvh> mesh;                // mesh: object frame, scaled
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();
  std::array<std::uint8_t, 3> colour_rgb{200, 200, 200};
  MaterialModel material;                             // opaque unless the spec says otherwise

  // the nearest hit of a base-frame ray; the normal is in the base frame
  std::optional<Hit> intersect(const Ray& ray_base, double t_min = 0.0) const;
  // the shape's extent in its own frame (box: its edges; mesh: its vertices' bounds)
  Eigen::AlignedBox3d localBounds() const;
  // The tightest box of the true surface. Box, cylinder, sphere: exact. Mesh: the smallest of
  // the boxes aligned with the object z axis, found by a 0.1 degree search of the rotation about
  // it (a mug standing on a table; a gravity-aligned box is what the fitter is compared with).
  TrueBox trueBox() const;
  double surfaceArea() const;
};

// `count` points on the object's whole true surface (including the parts no camera sees, the
// bottom face on the table too), area-uniform, deterministic for a seed, in the base frame.
std::vector<Eigen::Vector3d> sampleSurface(const RenderObject& object, std::size_t count, std::uint64_t seed);

}  // namespace tangent::render
