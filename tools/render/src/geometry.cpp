#include "tangent/render/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <random>

#include "random.hpp"

namespace tangent::render {
namespace {

// the normal faces the incoming ray (Lambert shading and tests want the visible side)
Hit makeHit(double t, Eigen::Vector3d normal, const Eigen::Vector3d& direction) {
  normal.normalize();
  if (normal.dot(direction) > 0) normal = -normal;
  return {t, normal};
}

// entry and exit of a ray through an axis-aligned box; false when it misses
bool slabs(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Ray& ray, double* t_near, double* t_far,
           int* near_axis, int* far_axis) {
  double t0 = -std::numeric_limits<double>::infinity(), t1 = std::numeric_limits<double>::infinity();
  *near_axis = *far_axis = 0;
  for (int i = 0; i < 3; ++i) {
    const double o = ray.origin[i], d = ray.direction[i];
    if (d == 0) {
      if (o < lo[i] || o > hi[i]) return false;
      continue;
    }
    double a = (lo[i] - o) / d, b = (hi[i] - o) / d;
    if (a > b) std::swap(a, b);
    if (a > t0) {
      t0 = a;
      *near_axis = i;
    }
    if (b < t1) {
      t1 = b;
      *far_axis = i;
    }
    if (t0 > t1) return false;
  }
  *t_near = t0;
  *t_far = t1;
  return true;
}

}  // namespace

std::optional<Hit> intersectBox(const Eigen::Vector3d& half_extents_m, const Ray& ray, double t_min) {
  double t0, t1;
  int a0, a1;
  if (!slabs(-half_extents_m, half_extents_m, ray, &t0, &t1, &a0, &a1)) return std::nullopt;
  if (t0 > t_min) return makeHit(t0, Eigen::Vector3d::Unit(a0), ray.direction);
  if (t1 > t_min) return makeHit(t1, Eigen::Vector3d::Unit(a1), ray.direction);
  return std::nullopt;
}

std::optional<Hit> intersectCylinder(double radius_m, double half_height_m, const Ray& ray, double t_min) {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  std::optional<Hit> best;
  auto consider = [&](double t, const Eigen::Vector3d& normal) {
    if (t > t_min && (!best || t < best->t)) best = makeHit(t, normal, d);
  };
  // the side: (ox + t dx)^2 + (oy + t dy)^2 = r^2 within the caps
  const double a = d.x() * d.x() + d.y() * d.y();
  if (a > 0) {
    const double b = 2 * (o.x() * d.x() + o.y() * d.y());
    const double c = o.x() * o.x() + o.y() * o.y() - radius_m * radius_m;
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double s = std::sqrt(disc);
      // the numerically stable pair of roots
      const double q = -0.5 * (b + (b >= 0 ? s : -s));
      for (double t : {q / a, q != 0 ? c / q : q / a}) {
        const Eigen::Vector3d p = o + t * d;
        if (std::abs(p.z()) <= half_height_m) consider(t, Eigen::Vector3d(p.x(), p.y(), 0));
      }
    }
  }
  // the caps
  if (d.z() != 0) {
    for (double z : {-half_height_m, half_height_m}) {
      const double t = (z - o.z()) / d.z();
      const Eigen::Vector3d p = o + t * d;
      if (p.x() * p.x() + p.y() * p.y() <= radius_m * radius_m) consider(t, Eigen::Vector3d::UnitZ());
    }
  }
  return best;
}

std::optional<Hit> intersectSphere(double radius_m, const Ray& ray, double t_min) {
  const Eigen::Vector3d& o = ray.origin;
  const Eigen::Vector3d& d = ray.direction;
  const double a = d.squaredNorm();
  const double b = 2 * o.dot(d);
  const double c = o.squaredNorm() - radius_m * radius_m;
  const double disc = b * b - 4 * a * c;
  if (disc < 0 || a == 0) return std::nullopt;
  const double s = std::sqrt(disc);
  const double q = -0.5 * (b + (b >= 0 ? s : -s));
  double t0 = q / a, t1 = q != 0 ? c / q : t0;
  if (t0 > t1) std::swap(t0, t1);
  for (double t : {t0, t1})
    if (t > t_min) return makeHit(t, o + t * d, d);
  return std::nullopt;
}

std::optional<Hit> intersectTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                                     const Ray& ray, double t_min) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a;
  const Eigen::Vector3d p = ray.direction.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-300) return std::nullopt;
  const double inv = 1.0 / det;
  const Eigen::Vector3d s = ray.origin - a;
  const double u = s.dot(p) * inv;
  if (u < 0 || u > 1) return std::nullopt;
  const Eigen::Vector3d q = s.cross(e1);
  const double v = ray.direction.dot(q) * inv;
  if (v < 0 || u + v > 1) return std::nullopt;
  const double t = e2.dot(q) * inv;
  if (!(t > t_min)) return std::nullopt;
  return makeHit(t, e1.cross(e2), ray.direction);
}

MeshBvh::MeshBvh(constraints::TriangleMesh mesh) : mesh_(std::move(mesh)) {
  order_.resize(mesh_.triangles.size());
  for (std::size_t i = 0; i < order_.size(); ++i) order_[i] = static_cast<int>(i);
  nodes_.reserve(order_.size() / 2 + 2);
  if (!order_.empty()) build(0, static_cast<int>(order_.size()), 0);
}

int MeshBvh::build(int first, int count, int depth) {
  // nodes_ grows below: keep the index, not a reference
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  auto vertex = [&](int tri_index, int k) -> const Eigen::Vector3d& {
    return mesh_.vertices[static_cast<std::size_t>(mesh_.triangles[static_cast<std::size_t>(tri_index)][k])];
  };
  Eigen::AlignedBox3d bounds, centroids;
  for (int i = first; i < first + count; ++i) {
    const int tri = order_[static_cast<std::size_t>(i)];
    for (int k = 0; k < 3; ++k) bounds.extend(vertex(tri, k));
    centroids.extend(Eigen::Vector3d((vertex(tri, 0) + vertex(tri, 1) + vertex(tri, 2)) / 3.0));
  }
  nodes_[static_cast<std::size_t>(index)].bounds = bounds;
  if (count <= 4 || depth >= kMaxDepth) {
    nodes_[static_cast<std::size_t>(index)].first = first;
    nodes_[static_cast<std::size_t>(index)].count = count;
    return index;
  }
  int axis = 0;
  centroids.sizes().maxCoeff(&axis);
  auto centre = [&](int tri) { return vertex(tri, 0)[axis] + vertex(tri, 1)[axis] + vertex(tri, 2)[axis]; };
  const int half = count / 2;
  // ties broken by index, so the tree (and so every render) is the same on every standard library
  std::nth_element(order_.begin() + first, order_.begin() + first + half, order_.begin() + first + count,
                   [&](int x, int y) {
                     const double cx = centre(x), cy = centre(y);
                     return cx < cy || (cx == cy && x < y);
                   });
  const int left = build(first, half, depth + 1);
  const int right = build(first + half, count - half, depth + 1);
  nodes_[static_cast<std::size_t>(index)].left = left;
  nodes_[static_cast<std::size_t>(index)].right = right;
  return index;
}

std::optional<Hit> MeshBvh::intersect(const Ray& ray, double t_min) const {
  std::optional<Hit> best;
  if (order_.empty()) return best;
  int stack[2 * kMaxDepth + 2];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    double t0, t1;
    int a0, a1;
    if (!slabs(node.bounds.min(), node.bounds.max(), ray, &t0, &t1, &a0, &a1)) continue;
    if (t1 < t_min || (best && t0 > best->t)) continue;
    if (node.count > 0) {
      for (int i = node.first; i < node.first + node.count; ++i) {
        const Eigen::Vector3i& tri = mesh_.triangles[static_cast<std::size_t>(order_[static_cast<std::size_t>(i)])];
        auto hit = intersectTriangle(mesh_.vertices[static_cast<std::size_t>(tri[0])],
                                     mesh_.vertices[static_cast<std::size_t>(tri[1])],
                                     mesh_.vertices[static_cast<std::size_t>(tri[2])], ray, t_min);
        if (hit && (!best || hit->t < best->t)) best = hit;
      }
    } else {
      // depth <= kMaxDepth bounds the stack: at most one pending sibling per level
      stack[top++] = node.left;
      stack[top++] = node.right;
    }
  }
  return best;
}

bool TrueBox::contains(const Eigen::Vector3d& p_base, double tolerance_m) const {
  const Eigen::Vector3d local = R_base_box.transpose() * (p_base - center_m);
  for (int i = 0; i < 3; ++i)
    if (std::abs(local[i]) > size_m[i] / 2 + tolerance_m) return false;
  return true;
}

double boxIoU(const TrueBox& a_in, const TrueBox& b_in, int samples) {
  // integrate along lines through the smaller box: its volume resolves the overlap best
  const bool swap = b_in.volume() < a_in.volume();
  const TrueBox& a = swap ? b_in : a_in;
  const TrueBox& b = swap ? a_in : b_in;
  const double va = a.volume(), vb = b.volume();
  if (!(va > 0) || !(vb > 0)) return 0.0;
  samples = std::max(samples, 1);
  const Eigen::Vector3d ha = a.size_m / 2, hb = b.size_m / 2;
  const Eigen::Matrix3d R_b_a = b.R_base_box.transpose() * a.R_base_box;
  const Eigen::Vector3d u = R_b_a.col(0);  // a's x axis in b's frame: the line direction
  double length_sum = 0;
  for (int j = 0; j < samples; ++j) {
    for (int k = 0; k < samples; ++k) {
      const double y = -ha.y() + (j + 0.5) * a.size_m.y() / samples;
      const double z = -ha.z() + (k + 0.5) * a.size_m.z() / samples;
      // q(s) = q0 + s u in b's frame, s in [-ha.x, ha.x]
      const Eigen::Vector3d q0 =
          b.R_base_box.transpose() * (a.center_m + a.R_base_box * Eigen::Vector3d(0, y, z) - b.center_m);
      double lo = -ha.x(), hi = ha.x();
      for (int i = 0; i < 3 && lo < hi; ++i) {
        if (u[i] == 0) {
          if (std::abs(q0[i]) > hb[i]) hi = lo;
          continue;
        }
        double s0 = (-hb[i] - q0[i]) / u[i], s1 = (hb[i] - q0[i]) / u[i];
        if (s0 > s1) std::swap(s0, s1);
        lo = std::max(lo, s0);
        hi = std::min(hi, s1);
      }
      if (hi > lo) length_sum += hi - lo;
    }
  }
  const double intersection = length_sum * (a.size_m.y() / samples) * (a.size_m.z() / samples);
  return intersection / (va + vb - intersection);
}

bool boxesOverlap(const TrueBox& a, const TrueBox& b) {
  const Eigen::Vector3d ha = a.size_m / 2, hb = b.size_m / 2;
  const Eigen::Vector3d d = b.center_m - a.center_m;
  auto separated = [&](const Eigen::Vector3d& axis) {
    if (axis.squaredNorm() < 1e-18) return false;  // parallel edges: covered by the face axes
    double ra = 0, rb = 0;
    for (int i = 0; i < 3; ++i) {
      ra += ha[i] * std::abs(axis.dot(a.R_base_box.col(i)));
      rb += hb[i] * std::abs(axis.dot(b.R_base_box.col(i)));
    }
    return std::abs(axis.dot(d)) > ra + rb;
  };
  for (int i = 0; i < 3; ++i)
    if (separated(a.R_base_box.col(i)) || separated(b.R_base_box.col(i))) return false;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      if (separated(a.R_base_box.col(i).cross(b.R_base_box.col(j)))) return false;
  return true;
}

const char* toString(Shape shape) {
  switch (shape) {
    case Shape::kCylinder: return "cylinder";
    case Shape::kSphere: return "sphere";
    case Shape::kMesh: return "mesh";
    default: return "box";
  }
}

const char* toString(Material material) {
  switch (material) {
    case Material::kTransparent: return "transparent";
    case Material::kDark: return "dark";
    case Material::kSpecular: return "specular";
    default: return "opaque";
  }
}

std::optional<Hit> RenderObject::intersect(const Ray& ray_base, double t_min) const {
  // the affine map keeps t: a base-frame depth is an object-frame parameter
  const Eigen::Matrix3d R_object_base = T_base_object.linear().transpose();
  const Ray local{R_object_base * (ray_base.origin - T_base_object.translation()), R_object_base * ray_base.direction};
  std::optional<Hit> hit;
  switch (shape) {
    case Shape::kBox: hit = intersectBox(size_m / 2, local, t_min); break;
    case Shape::kCylinder: hit = intersectCylinder(radius_m, height_m / 2, local, t_min); break;
    case Shape::kSphere: hit = intersectSphere(radius_m, local, t_min); break;
    case Shape::kMesh:
      if (mesh) hit = mesh->intersect(local, t_min);
      break;
  }
  if (hit) hit->normal = T_base_object.linear() * hit->normal;
  return hit;
}

Eigen::AlignedBox3d RenderObject::localBounds() const {
  switch (shape) {
    case Shape::kCylinder: {
      const Eigen::Vector3d h(radius_m, radius_m, height_m / 2);
      return {-h, h};
    }
    case Shape::kSphere: return {Eigen::Vector3d::Constant(-radius_m), Eigen::Vector3d::Constant(radius_m)};
    case Shape::kMesh: return mesh ? mesh->mesh().bounds() : Eigen::AlignedBox3d(Eigen::Vector3d::Zero());
    default: return {-size_m / 2, size_m / 2};
  }
}

TrueBox RenderObject::trueBox() const {
  TrueBox box;
  if (shape != Shape::kMesh || !mesh || mesh->mesh().vertices.empty()) {
    const Eigen::AlignedBox3d local = localBounds();
    box.center_m = T_base_object * local.center();
    box.R_base_box = T_base_object.linear();
    box.size_m = local.sizes();
    return box;
  }
  const auto& vertices = mesh->mesh().vertices;
  double best_area = std::numeric_limits<double>::infinity();
  Eigen::AlignedBox3d best_bounds;
  double best_angle = 0;
  for (int step = 0; step < 900; ++step) {
    const double angle = step * M_PI / 1800;
    const double c = std::cos(angle), s = std::sin(angle);
    Eigen::AlignedBox3d bounds;
    // coordinates in the box frame Rz(angle): R^T v
    for (const auto& v : vertices) bounds.extend(Eigen::Vector3d(c * v.x() + s * v.y(), -s * v.x() + c * v.y(), v.z()));
    const double area = bounds.sizes().x() * bounds.sizes().y();
    if (area < best_area) {
      best_area = area;
      best_bounds = bounds;
      best_angle = angle;
    }
  }
  const Eigen::Matrix3d R_object_box = Eigen::AngleAxisd(best_angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  box.center_m = T_base_object * (R_object_box * best_bounds.center());
  box.R_base_box = T_base_object.linear() * R_object_box;
  box.size_m = best_bounds.sizes();
  return box;
}

double RenderObject::surfaceArea() const {
  switch (shape) {
    case Shape::kCylinder: return 2 * M_PI * radius_m * height_m + 2 * M_PI * radius_m * radius_m;
    case Shape::kSphere: return 4 * M_PI * radius_m * radius_m;
    case Shape::kMesh: return mesh ? mesh->mesh().area() : 0.0;
    default: return 2 * (size_m.x() * size_m.y() + size_m.y() * size_m.z() + size_m.z() * size_m.x());
  }
}

std::vector<Eigen::Vector3d> sampleSurface(const RenderObject& object, std::size_t count, std::uint64_t seed) {
  detail::Rng rng(detail::mixSeed(seed));
  std::vector<Eigen::Vector3d> points;
  points.reserve(count);
  // pick a part by its area, then a uniform point on it
  std::vector<double> cdf;
  auto pick = [&](double u) {
    return static_cast<std::size_t>(std::upper_bound(cdf.begin(), cdf.end(), u * cdf.back()) - cdf.begin());
  };
  const Eigen::Vector3d h = object.size_m / 2;
  const double r = object.radius_m, hh = object.height_m / 2;
  const constraints::TriangleMesh* mesh = object.mesh ? &object.mesh->mesh() : nullptr;
  switch (object.shape) {
    case Shape::kBox: {
      const double ax = object.size_m.y() * object.size_m.z(), ay = object.size_m.x() * object.size_m.z(),
                   az = object.size_m.x() * object.size_m.y();
      cdf = {ax, 2 * ax, 2 * ax + ay, 2 * ax + 2 * ay, 2 * ax + 2 * ay + az, 2 * ax + 2 * ay + 2 * az};
      break;
    }
    case Shape::kCylinder: {
      const double side = 2 * M_PI * r * object.height_m, cap = M_PI * r * r;
      cdf = {side, side + cap, side + 2 * cap};
      break;
    }
    case Shape::kSphere: cdf = {1.0}; break;
    case Shape::kMesh: {
      if (!mesh) return points;
      double sum = 0;
      for (const auto& t : mesh->triangles) {
        const Eigen::Vector3d& a = mesh->vertices[static_cast<std::size_t>(t[0])];
        sum += 0.5 * (mesh->vertices[static_cast<std::size_t>(t[1])] - a)
                         .cross(mesh->vertices[static_cast<std::size_t>(t[2])] - a)
                         .norm();
        cdf.push_back(sum);
      }
      break;
    }
  }
  if (cdf.empty() || !(cdf.back() > 0)) return points;
  for (std::size_t n = 0; n < count; ++n) {
    const std::size_t part = std::min(pick(rng.uniform()), cdf.size() - 1);
    const double u = rng.uniform(), v = rng.uniform();
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    switch (object.shape) {
      case Shape::kBox: {
        const int axis = static_cast<int>(part / 2);
        const double sign = part % 2 == 0 ? -1.0 : 1.0;
        const int i = (axis + 1) % 3, j = (axis + 2) % 3;
        p[axis] = sign * h[axis];
        p[i] = (2 * u - 1) * h[i];
        p[j] = (2 * v - 1) * h[j];
        break;
      }
      case Shape::kCylinder: {
        const double phi = 2 * M_PI * u;
        if (part == 0) {
          p = Eigen::Vector3d(r * std::cos(phi), r * std::sin(phi), (2 * v - 1) * hh);
        } else {
          const double rho = r * std::sqrt(v);  // area-uniform on the disc
          p = Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), part == 1 ? -hh : hh);
        }
        break;
      }
      case Shape::kSphere: {
        // uniform on the sphere: z uniform in [-1, 1] (Archimedes), azimuth uniform
        const double z = 2 * u - 1, phi = 2 * M_PI * v, rho = std::sqrt(std::max(0.0, 1 - z * z));
        p = r * Eigen::Vector3d(rho * std::cos(phi), rho * std::sin(phi), z);
        break;
      }
      case Shape::kMesh: {
        const Eigen::Vector3i& t = mesh->triangles[part];
        const double su = std::sqrt(u);  // uniform barycentric coordinates
        p = (1 - su) * mesh->vertices[static_cast<std::size_t>(t[0])] +
            su * (1 - v) * mesh->vertices[static_cast<std::size_t>(t[1])] +
            su * v * mesh->vertices[static_cast<std::size_t>(t[2])];
        break;
      }
    }
    points.push_back(object.T_base_object * p);
  }
  return points;
}

}  // namespace tangent::render
