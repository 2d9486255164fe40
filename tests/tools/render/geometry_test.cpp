// Ray-shape intersections against analytic values, the BVH against brute force, true boxes,
// box IoU and overlap, and surface sampling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "tangent/render/geometry.hpp"

namespace tangent::render {
namespace {

constexpr double kTol = 1e-12;

TEST(RenderIntersect, BoxFromOutsideAlongEachAxis) {
  const Eigen::Vector3d h(0.1, 0.2, 0.3);
  for (int axis = 0; axis < 3; ++axis) {
    Ray ray;
    ray.origin = Eigen::Vector3d::Zero();
    ray.origin[axis] = -2.0;
    ray.direction = Eigen::Vector3d::Unit(axis);
    auto hit = intersectBox(h, ray);
    ASSERT_TRUE(hit);
    EXPECT_NEAR(hit->t, 2.0 - h[axis], kTol);
    EXPECT_NEAR(hit->normal[axis], -1.0, kTol);
  }
}

TEST(RenderIntersect, BoxOblique) {
  // from (1, 1, 1) towards the origin with an unnormalised direction: t is in its units
  const Ray ray{Eigen::Vector3d(1, 1, 1), Eigen::Vector3d(-2, -2, -2)};
  auto hit = intersectBox(Eigen::Vector3d::Constant(0.5), ray);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.25, kTol);  // reaches the corner (0.5, 0.5, 0.5)
}

TEST(RenderIntersect, BoxMissAndInside) {
  EXPECT_FALSE(intersectBox(Eigen::Vector3d::Constant(0.5), {Eigen::Vector3d(0, 2, 0), Eigen::Vector3d(1, 0, 0)}));
  EXPECT_FALSE(intersectBox(Eigen::Vector3d::Constant(0.5), {Eigen::Vector3d(2, 0, 0), Eigen::Vector3d(1, 0, 0)}));
  // from inside: the exit face, normal against the ray
  auto hit = intersectBox(Eigen::Vector3d::Constant(0.5), {Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(1, 0, 0)});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 0.4, kTol);
  EXPECT_NEAR(hit->normal.x(), -1.0, kTol);
}

TEST(RenderIntersect, CylinderSideCapAndMiss) {
  const double r = 0.1, hh = 0.2;
  // side, through the axis
  auto side = intersectCylinder(r, hh, {Eigen::Vector3d(-1, 0, 0.05), Eigen::Vector3d(1, 0, 0)});
  ASSERT_TRUE(side);
  EXPECT_NEAR(side->t, 0.9, kTol);
  EXPECT_NEAR(side->normal.x(), -1.0, kTol);
  // side, off-axis chord: x = -sqrt(r^2 - y^2)
  auto chord = intersectCylinder(r, hh, {Eigen::Vector3d(-1, 0.06, 0), Eigen::Vector3d(1, 0, 0)});
  ASSERT_TRUE(chord);
  EXPECT_NEAR(chord->t, 1 - std::sqrt(r * r - 0.06 * 0.06), 1e-12);
  // top cap from above
  auto cap = intersectCylinder(r, hh, {Eigen::Vector3d(0.03, 0.02, 1), Eigen::Vector3d(0, 0, -1)});
  ASSERT_TRUE(cap);
  EXPECT_NEAR(cap->t, 1 - hh, kTol);
  EXPECT_NEAR(cap->normal.z(), 1.0, kTol);
  // passes above the top cap, and beside the side
  EXPECT_FALSE(intersectCylinder(r, hh, {Eigen::Vector3d(-1, 0, 0.25), Eigen::Vector3d(1, 0, 0)}));
  EXPECT_FALSE(intersectCylinder(r, hh, {Eigen::Vector3d(0.11, 0, 1), Eigen::Vector3d(0, 0, -1)}));
  // a slanted ray entering through the cap edge region hits the nearer of cap and side
  auto slant = intersectCylinder(r, hh, {Eigen::Vector3d(-0.3, 0, 0.5), Eigen::Vector3d(1, 0, -1)});
  ASSERT_TRUE(slant);
  // side at x = -0.1 would need t = 0.2, z = 0.3 > hh: so the cap z = 0.2 at t = 0.3, x = 0
  EXPECT_NEAR(slant->t, 0.3, kTol);
}

TEST(RenderIntersect, Sphere) {
  auto hit = intersectSphere(0.25, {Eigen::Vector3d(0, 0, -3), Eigen::Vector3d(0, 0, 2)});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, (3 - 0.25) / 2, kTol);
  EXPECT_NEAR(hit->normal.z(), -1.0, kTol);
  // grazing just outside and just inside the silhouette
  EXPECT_FALSE(intersectSphere(0.25, {Eigen::Vector3d(0.2501, 0, -3), Eigen::Vector3d(0, 0, 1)}));
  auto graze = intersectSphere(0.25, {Eigen::Vector3d(0.2, 0, -3), Eigen::Vector3d(0, 0, 1)});
  ASSERT_TRUE(graze);
  EXPECT_NEAR(graze->t, 3 - std::sqrt(0.25 * 0.25 - 0.04), kTol);
  // behind the origin: nothing
  EXPECT_FALSE(intersectSphere(0.25, {Eigen::Vector3d(0, 0, 3), Eigen::Vector3d(0, 0, 1)}));
}

TEST(RenderIntersect, TriangleBothFaces) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  auto front = intersectTriangle(a, b, c, {Eigen::Vector3d(0.2, 0.2, 1), Eigen::Vector3d(0, 0, -1)});
  auto back = intersectTriangle(a, b, c, {Eigen::Vector3d(0.2, 0.2, -1), Eigen::Vector3d(0, 0, 1)});
  ASSERT_TRUE(front && back);
  EXPECT_NEAR(front->t, 1, kTol);
  EXPECT_NEAR(back->t, 1, kTol);
  EXPECT_NEAR(front->normal.z(), 1, kTol);
  EXPECT_NEAR(back->normal.z(), -1, kTol);
  EXPECT_FALSE(intersectTriangle(a, b, c, {Eigen::Vector3d(0.6, 0.6, 1), Eigen::Vector3d(0, 0, -1)}));
}

constraints::TriangleMesh mugMesh() {
  auto mesh = constraints::loadMesh(std::string(TANGENT_SOURCE_DIR) + "/data/scenes/meshes/mug.obj");
  EXPECT_TRUE(mesh) << mesh.message();
  return mesh ? std::move(mesh).value() : constraints::TriangleMesh{};
}

TEST(RenderBvh, AgreesWithBruteForce) {
  const auto mesh = mugMesh();
  ASSERT_GT(mesh.triangles.size(), 900u);
  const MeshBvh bvh(mesh);
  EXPECT_GT(bvh.nodeCount(), 100);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> around(-0.15, 0.15), target(-0.05, 0.1);
  int hits = 0;
  for (int i = 0; i < 2000; ++i) {
    const Ray ray{Eigen::Vector3d(around(rng), around(rng), 0.05 + around(rng)) * 3,
                  Eigen::Vector3d(target(rng), target(rng), target(rng))};
    const Ray aimed{ray.origin, ray.direction - ray.origin};
    std::optional<Hit> brute;
    for (const auto& t : mesh.triangles) {
      auto h = intersectTriangle(mesh.vertices[t[0]], mesh.vertices[t[1]], mesh.vertices[t[2]], aimed);
      if (h && (!brute || h->t < brute->t)) brute = h;
    }
    const auto fast = bvh.intersect(aimed);
    ASSERT_EQ(brute.has_value(), fast.has_value()) << "ray " << i;
    if (brute) {
      ++hits;
      EXPECT_NEAR(brute->t, fast->t, 1e-12) << "ray " << i;
    }
  }
  EXPECT_GT(hits, 500);  // the rays are aimed at the mug: most must hit
}

TEST(RenderObject, IntersectAppliesThePose) {
  RenderObject o;
  o.shape = Shape::kBox;
  o.size_m = Eigen::Vector3d(0.2, 0.1, 0.4);
  o.T_base_object = Eigen::Translation3d(1, 2, 0.2) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ());
  // rotated 90 degrees about z: the 0.2 edge now lies along base y
  auto hit = o.intersect({Eigen::Vector3d(1, 0, 0.2), Eigen::Vector3d(0, 1, 0)});
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->t, 2 - 0.1, kTol);
  EXPECT_NEAR(hit->normal.y(), -1, kTol);
  const TrueBox box = o.trueBox();
  EXPECT_TRUE(box.center_m.isApprox(Eigen::Vector3d(1, 2, 0.2)));
  EXPECT_NEAR(box.volume(), 0.2 * 0.1 * 0.4, kTol);
}

TEST(RenderObject, MeshTrueBoxHoldsEveryVertexAndIsTight) {
  RenderObject o;
  o.shape = Shape::kMesh;
  o.mesh = std::make_shared<const MeshBvh>(mugMesh());
  o.T_base_object = Eigen::Translation3d(0.5, 0.3, 0) * Eigen::AngleAxisd(2.0, Eigen::Vector3d::UnitZ());
  const TrueBox box = o.trueBox();
  for (const auto& v : o.mesh->mesh().vertices) EXPECT_TRUE(box.contains(o.T_base_object * v, 1e-9));
  // no larger than the object-frame bounds (the search includes angle 0)
  EXPECT_LE(box.volume(), o.localBounds().volume() + 1e-15);
  EXPECT_NEAR(box.R_base_box.determinant(), 1.0, 1e-12);
}

TEST(RenderObject, MaterialDefaultsAndNames) {
  const RenderObject o;
  EXPECT_EQ(o.material.type, Material::kOpaque);  // what every object was before materials
  EXPECT_STREQ(toString(Material::kOpaque), "opaque");
  EXPECT_STREQ(toString(Material::kTransparent), "transparent");
  EXPECT_STREQ(toString(Material::kDark), "dark");
  EXPECT_STREQ(toString(Material::kSpecular), "specular");
  MaterialModel m;
  EXPECT_TRUE(m == MaterialModel{});
  m.rim_probability = 0.5;
  EXPECT_TRUE(m != MaterialModel{});
}

TEST(RenderBoxes, IoUAnalytic) {
  TrueBox a;
  a.size_m = Eigen::Vector3d(1, 1, 1);
  EXPECT_NEAR(boxIoU(a, a), 1.0, 1e-12);
  TrueBox b = a;
  b.center_m.x() = 0.5;  // overlap 0.5, union 1.5
  EXPECT_NEAR(boxIoU(a, b), 1.0 / 3.0, 1e-12);
  b.center_m.x() = 2;
  EXPECT_EQ(boxIoU(a, b), 0.0);
  // a unit square and the same square turned 45 degrees: overlap is the regular octagon
  TrueBox c = a;
  c.R_base_box = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const double octagon = 2 * (std::sqrt(2.0) - 1);  // area of the octagon inscribed in the unit square
  EXPECT_NEAR(boxIoU(a, c, 400), octagon / (2 - octagon), 2e-3);
  // a small box inside a large one: IoU = volume ratio
  TrueBox small = a;
  small.size_m = Eigen::Vector3d(0.5, 0.5, 0.5);
  small.R_base_box = c.R_base_box;
  EXPECT_NEAR(boxIoU(a, small), 0.125, 1e-12);
}

TEST(RenderBoxes, OverlapSeparatingAxes) {
  TrueBox a, b;
  a.size_m = b.size_m = Eigen::Vector3d(1, 1, 1);
  b.center_m = Eigen::Vector3d(0.99, 0, 0);
  EXPECT_TRUE(boxesOverlap(a, b));
  b.center_m = Eigen::Vector3d(1.01, 0, 0);
  EXPECT_FALSE(boxesOverlap(a, b));
  // diagonal neighbours: only a rotated box's corner reaches
  b.center_m = Eigen::Vector3d(1.1, 1.1, 0);
  EXPECT_FALSE(boxesOverlap(a, b));
  b.R_base_box = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  b.size_m = Eigen::Vector3d(2, 0.2, 1);
  EXPECT_TRUE(boxesOverlap(a, b));
}

// distance of a point to the surface of the shape (0 on it), in the object frame
double surfaceDistance(const RenderObject& o, const Eigen::Vector3d& p_base) {
  const Eigen::Vector3d p = o.T_base_object.inverse() * p_base;
  switch (o.shape) {
    case Shape::kBox: return std::abs((p.cwiseAbs() - o.size_m / 2).maxCoeff());
    case Shape::kCylinder:
      return std::abs(std::max(std::hypot(p.x(), p.y()) - o.radius_m, std::abs(p.z()) - o.height_m / 2));
    case Shape::kSphere: return std::abs(p.norm() - o.radius_m);
    default: return 0;
  }
}

TEST(RenderSample, OnTheSurfaceAreaUniformAndSeeded) {
  RenderObject box;
  box.shape = Shape::kBox;
  box.size_m = Eigen::Vector3d(0.3, 0.2, 0.1);
  box.T_base_object = Eigen::Translation3d(0.4, -0.1, 0.05) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());
  RenderObject can;
  can.shape = Shape::kCylinder;
  can.radius_m = 0.04;
  can.height_m = 0.12;
  RenderObject ball;
  ball.shape = Shape::kSphere;
  ball.radius_m = 0.05;
  for (const RenderObject* o : {&box, &can, &ball}) {
    const auto points = sampleSurface(*o, 20000, 5);
    ASSERT_EQ(points.size(), 20000u);
    const TrueBox tb = o->trueBox();
    for (const auto& p : points) {
      ASSERT_LT(surfaceDistance(*o, p), 1e-12);
      ASSERT_TRUE(tb.contains(p, 1e-12));
    }
    EXPECT_EQ(points, sampleSurface(*o, 20000, 5));
    EXPECT_NE(points, sampleSurface(*o, 20000, 6));
  }
  // box: the share of points on the two x faces is their share of the area (0.02 * 2 / 0.22)
  const auto points = sampleSurface(box, 20000, 9);
  int on_x = 0;
  for (const auto& p : points) {
    const Eigen::Vector3d l = box.T_base_object.inverse() * p;
    if (std::abs(std::abs(l.x()) - 0.15) < 1e-12) ++on_x;
  }
  const double expected = 2 * 0.2 * 0.1 / box.surfaceArea();
  EXPECT_NEAR(on_x / 20000.0, expected, 4 * std::sqrt(expected * (1 - expected) / 20000));
  // cylinder: the caps' share
  int on_caps = 0;
  for (const auto& p : sampleSurface(can, 20000, 3))
    if (std::abs(std::abs(p.z()) - 0.06) < 1e-12) ++on_caps;
  const double caps = 2 * M_PI * 0.04 * 0.04 / can.surfaceArea();
  EXPECT_NEAR(on_caps / 20000.0, caps, 4 * std::sqrt(caps * (1 - caps) / 20000));
}

TEST(RenderSample, MeshPointsLieOnTriangles) {
  RenderObject o;
  o.shape = Shape::kMesh;
  o.mesh = std::make_shared<const MeshBvh>(mugMesh());
  const auto points = sampleSurface(o, 500, 1);
  ASSERT_EQ(points.size(), 500u);
  const TrueBox box = o.trueBox();
  for (const auto& p : points) {
    ASSERT_TRUE(box.contains(p, 1e-9));
    // some triangle holds the point: a short ray through it along any normal hits at t ~ 0
    double best = 1e9;
    for (const auto& t : o.mesh->mesh().triangles) {
      const Eigen::Vector3d& a = o.mesh->mesh().vertices[t[0]];
      const Eigen::Vector3d n = (o.mesh->mesh().vertices[t[1]] - a).cross(o.mesh->mesh().vertices[t[2]] - a);
      if (n.norm() < 1e-15) continue;
      auto hit = intersectTriangle(a, o.mesh->mesh().vertices[t[1]], o.mesh->mesh().vertices[t[2]],
                                   {p - 1e-6 * n.normalized(), n.normalized()}, -1.0);
      if (hit) best = std::min(best, std::abs(hit->t - 1e-6));
    }
    ASSERT_LT(best, 1e-9);
  }
}

}  // namespace
}  // namespace tangent::render
