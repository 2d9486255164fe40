// Minimum-volume oriented bounding boxes (see oriented_box.hpp for the guarantees).
//
// Why every point is contained: the search (hull, candidates, refinement) only chooses a
// rotation. The box itself is always built by assembleBox(), which measures the extents of *all*
// input points along the chosen axes, so a hull that missed a point, a rounding error in the
// search or a suboptimal rotation can only cost volume, never containment.
//
// How near-optimality is reached (O'Rourke 1985: a minimum box has two adjacent faces flush with
// hull edges; in practice one face is very often flush with a hull face):
//  1. quickhull reduces the points to hull vertices S (all later work is O(|S|) per evaluation);
//  2. candidates: the covariance axes and hull face normals (clustered by direction, largest
//     area first); for a candidate axis n the best rotation about n is exact: the 2D
//     minimum-area rectangle (rotating calipers) of S projected onto the plane perpendicular to n;
//  3. the best few candidates are refined on SO(3): exact 1D minimisation about each current box
//     axis (the same 2D subproblem) alternated with a pattern search over small rotations about
//     13 axes with shrinking steps, until neither improves. Volumes are compared with the same
//     thickness-clamped objective that the final box has.

#include "tangent/perception/oriented_box.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace tangent::perception {
namespace {

using Eigen::Matrix3d;
using Eigen::Matrix3Xd;
using Eigen::Vector2d;
using Eigen::Vector3d;

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------------------------------------
// 2D: convex hull and minimum-area rectangle

double cross2(const Vector2d& o, const Vector2d& a, const Vector2d& b) {
  return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
}

// Akl-Toussaint: points strictly inside the polygon of the extreme points in 8 directions cannot
// be hull vertices; dropping them first makes the sort below cheap for large inputs.
void discardInterior2d(std::vector<Vector2d>* points) {
  if (points->size() < 64) return;
  static const double kDirs[8][2] = {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}};
  Vector2d extreme[8];
  double best[8];
  std::fill(best, best + 8, -kInf);
  for (const auto& p : *points)
    for (int k = 0; k < 8; ++k) {
      const double s = kDirs[k][0] * p.x() + kDirs[k][1] * p.y();
      if (s > best[k]) best[k] = s, extreme[k] = p;
    }
  // supports of directions in counter-clockwise order are in counter-clockwise order on the hull
  std::vector<std::pair<Vector2d, Vector2d>> edges;
  double scale = 0.0;
  for (int k = 0; k < 8; ++k) {
    const Vector2d& a = extreme[k];
    const Vector2d& b = extreme[(k + 1) % 8];
    scale = std::max(scale, (b - a).norm());
    if (a != b) edges.emplace_back(a, b);
  }
  if (edges.size() < 3) return;
  const double tol = 1e-12 * scale * scale;
  auto inside = [&](const Vector2d& p) {
    for (const auto& e : edges)
      if (!(cross2(e.first, e.second, p) > tol)) return false;
    return true;
  };
  points->erase(std::remove_if(points->begin(), points->end(), inside), points->end());
}

// Andrew's monotone chain: counter-clockwise, no repeated or collinear vertices. Reorders input.
// Returns 1 vertex for coincident input and 2 for collinear input.
std::vector<Vector2d> convexHull2d(std::vector<Vector2d>* points) {
  discardInterior2d(points);
  auto& p = *points;
  std::sort(p.begin(), p.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  const std::size_t n = p.size();
  if (n <= 2) return p;
  std::vector<Vector2d> h(2 * n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (k >= 2 && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = n - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross2(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// the thickness-clamped measure every comparison uses: the final box grows short edges to t
double clampedArea(double w, double h, double t) { return std::max(w, t) * std::max(h, t); }

// Unit direction of one side of the minimum-area rectangle enclosing a convex polygon (rotating
// calipers, Toussaint 1983: one side of the optimum is flush with a polygon edge), O(m).
Vector2d minAreaRectAxis(const std::vector<Vector2d>& h, double t) {
  const std::size_t m = h.size();
  if (m < 2) return Vector2d::UnitX();
  if (m == 2) return (h[1] - h[0]).normalized();
  auto next = [m](std::size_t i) { return i + 1 == m ? 0 : i + 1; };
  double best = kInf;
  Vector2d best_axis = Vector2d::UnitX();
  std::size_t j = 1, k = 1, l = 1;  // supports along +e, +n (farthest from the edge), -e
  for (std::size_t i = 0; i < m; ++i) {
    const Vector2d e = (h[next(i)] - h[i]).normalized();
    const Vector2d nrm(-e.y(), e.x());  // inward for a counter-clockwise polygon
    if (i == 0) j = next(i);
    for (std::size_t guard = 0; guard < m && (h[next(j)] - h[j]).dot(e) > 0; ++guard) j = next(j);
    if (i == 0) k = j;
    for (std::size_t guard = 0; guard < m && (h[next(k)] - h[k]).dot(nrm) > 0; ++guard) k = next(k);
    if (i == 0) l = k;
    for (std::size_t guard = 0; guard < m && (h[next(l)] - h[l]).dot(e) < 0; ++guard) l = next(l);
    const double area = clampedArea((h[j] - h[l]).dot(e), (h[k] - h[i]).dot(nrm), t);
    if (area < best) best = area, best_axis = e;
  }
  return best_axis;
}

// ---------------------------------------------------------------------------------------------
// 3D convex hull (quickhull, Barber et al. 1996) with a distance tolerance. It only steers the
// search, so on an inconsistency it reports failure instead of guessing and the caller searches
// over all points.

struct Hull3 {
  int dimension = 0;       // affine dimension of the input: 0 point, 1 line, 2 plane, 3 solid
  bool complete = false;   // dimension 3 and a consistent hull was built
  Vector3d line_direction = Vector3d::UnitX();  // dimension >= 1
  Vector3d plane_normal = Vector3d::UnitZ();    // dimension >= 2
  std::vector<int> vertices;
  std::vector<Vector3d> face_normals;  // outward, unit
  std::vector<double> face_areas;
};

class QuickHull {
 public:
  QuickHull(const Matrix3Xd& points, double eps) : p_(points), eps_(eps) {}

  // false on a numerical inconsistency (the horizon is not one loop, a sliver face)
  bool build(const std::array<int, 4>& simplex, Hull3* out) {
    const int n = static_cast<int>(p_.cols());
    const auto [a, b, c, d] = simplex;
    const int tet[4][4] = {{a, b, c, d}, {a, b, d, c}, {a, c, d, b}, {b, c, d, a}};
    for (const auto& f : tet) {
      // orient so that the opposite vertex is behind the face
      const Vector3d nrm = (p_.col(f[1]) - p_.col(f[0])).cross(p_.col(f[2]) - p_.col(f[0]));
      const bool flip = nrm.dot(p_.col(f[3]) - p_.col(f[0])) > 0;
      if (makeFace(f[0], flip ? f[2] : f[1], flip ? f[1] : f[2]) < 0) return false;
    }
    for (int f = 0; f < 4; ++f)
      for (int e = 0; e < 3; ++e) {
        const int from = faces_[f].v[e], to = faces_[f].v[(e + 1) % 3];
        for (int g = 0; g < 4; ++g)
          for (int e2 = 0; g != f && e2 < 3; ++e2)
            if (faces_[g].v[e2] == to && faces_[g].v[(e2 + 1) % 3] == from) faces_[f].nb[e] = g;
      }
    for (int i = 0; i < n; ++i) {
      if (i == a || i == b || i == c || i == d) continue;
      assign(i, 0, 4);
    }
    int iteration = 0;
    for (std::size_t fi = 0; fi < faces_.size(); ++fi) {
      while (faces_[fi].alive && !faces_[fi].outside.empty()) {
        if (++iteration > n + 4) return false;
        if (!addPoint(static_cast<int>(fi), iteration)) return false;
      }
    }
    std::vector<char> is_vertex(static_cast<std::size_t>(n), 0);
    for (const auto& f : faces_) {
      if (!f.alive) continue;
      for (int v : f.v) is_vertex[static_cast<std::size_t>(v)] = 1;
      out->face_normals.push_back(f.normal);
      out->face_areas.push_back(f.area);
    }
    for (int i = 0; i < n; ++i)
      if (is_vertex[static_cast<std::size_t>(i)]) out->vertices.push_back(i);
    return true;
  }

 private:
  struct Face {
    std::array<int, 3> v{};
    std::array<int, 3> nb{{-1, -1, -1}};  // neighbour across edge v[e] -> v[e+1]
    Vector3d normal = Vector3d::Zero();
    double offset = 0.0;
    double area = 0.0;
    bool alive = true;
    int visit = 0;
    std::vector<int> outside;  // points above this face, not yet on the hull
    int farthest = -1;
    double farthest_distance = 0.0;
  };
  struct Frame {
    int face, edge, remaining;
  };

  double distance(const Face& f, int i) const { return f.normal.dot(p_.col(i)) - f.offset; }

  int makeFace(int a, int b, int c) {
    Face f;
    f.v = {a, b, c};
    const Vector3d nrm = (p_.col(b) - p_.col(a)).cross(p_.col(c) - p_.col(a));
    const double len = nrm.norm();
    if (!(len > 0.0)) return -1;
    f.normal = nrm / len;
    f.offset = f.normal.dot(p_.col(a));
    f.area = 0.5 * len;
    faces_.push_back(std::move(f));
    return static_cast<int>(faces_.size()) - 1;
  }

  // first face of [first, last) that the point is above (by more than eps) takes it
  void assign(int i, std::size_t first, std::size_t last) {
    for (std::size_t f = first; f < last; ++f) {
      const double dist = distance(faces_[f], i);
      if (dist > eps_) {
        Face& face = faces_[f];
        face.outside.push_back(i);
        if (dist > face.farthest_distance) face.farthest_distance = dist, face.farthest = i;
        return;
      }
    }
  }

  bool addPoint(int start, int iteration) {
    const int eye = faces_[static_cast<std::size_t>(start)].farthest;
    // visible faces by depth-first search; visiting edges in counter-clockwise order from the
    // edge we came in by lists the horizon as one counter-clockwise loop
    visible_.clear();
    horizon_.clear();
    stack_.clear();
    faces_[static_cast<std::size_t>(start)].visit = iteration;
    visible_.push_back(start);
    stack_.push_back({start, 0, 3});
    while (!stack_.empty()) {
      Frame& top = stack_.back();
      if (top.remaining == 0) {
        stack_.pop_back();
        continue;
      }
      const int f = top.face, e = top.edge;
      top.edge = (e + 1) % 3;
      --top.remaining;
      const int g = faces_[static_cast<std::size_t>(f)].nb[static_cast<std::size_t>(e)];
      if (g < 0) return false;
      Face& fg = faces_[static_cast<std::size_t>(g)];
      if (fg.visit == iteration) continue;
      if (distance(fg, eye) > eps_) {
        fg.visit = iteration;
        visible_.push_back(g);
        const int back_to = faces_[static_cast<std::size_t>(f)].v[static_cast<std::size_t>((e + 1) % 3)];
        int entry = -1;
        for (int e2 = 0; e2 < 3; ++e2)
          if (fg.v[static_cast<std::size_t>(e2)] == back_to && fg.nb[static_cast<std::size_t>(e2)] == f) entry = e2;
        if (entry < 0) return false;
        stack_.push_back({g, (entry + 1) % 3, 2});
      } else {
        horizon_.push_back({f, e});
      }
    }
    // the horizon must be a single closed loop, or the visible set was not a disc
    const std::size_t h = horizon_.size();
    if (h < 3) return false;
    for (std::size_t i = 0; i < h; ++i) {
      const auto& [f0, e0] = horizon_[i];
      const auto& [f1, e1] = horizon_[(i + 1) % h];
      if (faces_[static_cast<std::size_t>(f0)].v[static_cast<std::size_t>((e0 + 1) % 3)] !=
          faces_[static_cast<std::size_t>(f1)].v[static_cast<std::size_t>(e1)])
        return false;
    }
    // cone of new faces from the horizon to the eye point
    const std::size_t first_new = faces_.size();
    for (const auto& [f, e] : horizon_) {
      const Face& old = faces_[static_cast<std::size_t>(f)];
      const int a = old.v[static_cast<std::size_t>(e)], b = old.v[static_cast<std::size_t>((e + 1) % 3)];
      const int outer = old.nb[static_cast<std::size_t>(e)];
      const int nf = makeFace(a, b, eye);
      if (nf < 0) return false;
      faces_[static_cast<std::size_t>(nf)].nb[0] = outer;
      Face& fo = faces_[static_cast<std::size_t>(outer)];
      for (int e2 = 0; e2 < 3; ++e2)
        if (fo.nb[static_cast<std::size_t>(e2)] == f && fo.v[static_cast<std::size_t>(e2)] == b)
          fo.nb[static_cast<std::size_t>(e2)] = nf;
    }
    for (std::size_t i = 0; i < h; ++i) {
      Face& nf = faces_[first_new + i];
      nf.nb[1] = static_cast<int>(first_new + (i + 1) % h);
      nf.nb[2] = static_cast<int>(first_new + (i + h - 1) % h);
    }
    // points above the removed faces go to the new ones, or are inside now
    for (int f : visible_) {
      Face& old = faces_[static_cast<std::size_t>(f)];
      old.alive = false;
      std::vector<int> orphans;
      orphans.swap(old.outside);
      for (int i : orphans)
        if (i != eye) assign(i, first_new, faces_.size());
    }
    return true;
  }

  const Matrix3Xd& p_;
  double eps_;
  std::vector<Face> faces_;
  std::vector<int> visible_;
  std::vector<std::pair<int, int>> horizon_;  // (visible face, edge) with a hidden neighbour
  std::vector<Frame> stack_;
};

// points: centred. Finds the affine dimension (relative tolerance 1e-9 of the extent) and, for
// solids, the hull; a failed build is retried with a coarser tolerance before giving up.
Hull3 convexHull3d(const Matrix3Xd& points) {
  Hull3 hull;
  const double scale = points.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) return hull;
  const double flat_tol = 1e-9 * scale;
  // the most distant pair among the axis extremes
  std::array<int, 6> extremes{};
  for (int axis = 0; axis < 3; ++axis) {
    Eigen::Index lo = 0, hi = 0;
    points.row(axis).minCoeff(&lo);
    points.row(axis).maxCoeff(&hi);
    extremes[static_cast<std::size_t>(2 * axis)] = static_cast<int>(lo);
    extremes[static_cast<std::size_t>(2 * axis + 1)] = static_cast<int>(hi);
  }
  int i0 = 0, i1 = 0;
  double best = -1.0;
  for (int a : extremes)
    for (int b : extremes)
      if (const double d = (points.col(a) - points.col(b)).squaredNorm(); d > best) best = d, i0 = a, i1 = b;
  if (std::sqrt(best) <= flat_tol) return hull;
  hull.dimension = 1;
  hull.line_direction = (points.col(i1) - points.col(i0)).normalized();
  const Vector3d& dir = hull.line_direction;
  // farthest from the line, then from the plane (plain loops: no N-sized temporaries)
  auto farthest = [&](auto&& distance) {
    std::pair<double, int> best_point{-1.0, 0};
    for (int i = 0; i < static_cast<int>(points.cols()); ++i)
      best_point = std::max(best_point, std::pair<double, int>{distance(points.col(i) - points.col(i0)), i});
    return best_point;
  };
  const auto [d2, i2] = farthest([&](const Vector3d& r) { return (r - dir * dir.dot(r)).norm(); });
  if (d2 <= flat_tol) return hull;
  hull.dimension = 2;
  hull.plane_normal = dir.cross(points.col(i2) - points.col(i0)).normalized();
  const Vector3d& nrm = hull.plane_normal;
  const auto [d3, i3] = farthest([&](const Vector3d& r) { return std::abs(nrm.dot(r)); });
  if (d3 <= flat_tol) return hull;
  hull.dimension = 3;
  for (double eps_rel : {1e-12, 1e-9}) {
    Hull3 attempt = hull;
    QuickHull qh(points, eps_rel * scale);
    if (qh.build({i0, i1, i2, i3}, &attempt)) {
      attempt.complete = true;
      return attempt;
    }
  }
  return hull;
}

// ---------------------------------------------------------------------------------------------
// the search on SO(3)

// Evaluates the thickness-clamped volume of the box with axes R around a fixed point set.
class VolumeObjective {
 public:
  VolumeObjective(const Matrix3Xd& support, double min_thickness_m)
      : s_(support), t_(min_thickness_m) {}

  double operator()(const Matrix3d& R) {
    // one pass, no temporary: this is the inner loop of the whole search
    const Vector3d a = R.col(0), b = R.col(1), c = R.col(2);
    double lo0 = kInf, lo1 = kInf, lo2 = kInf, hi0 = -kInf, hi1 = -kInf, hi2 = -kInf;
    const double* p = s_.data();
    for (Eigen::Index i = 0; i < s_.cols(); ++i, p += 3) {
      const double q0 = a.x() * p[0] + a.y() * p[1] + a.z() * p[2];
      const double q1 = b.x() * p[0] + b.y() * p[1] + b.z() * p[2];
      const double q2 = c.x() * p[0] + c.y() * p[1] + c.z() * p[2];
      lo0 = std::min(lo0, q0), hi0 = std::max(hi0, q0);
      lo1 = std::min(lo1, q1), hi1 = std::max(hi1, q1);
      lo2 = std::min(lo2, q2), hi2 = std::max(hi2, q2);
    }
    return std::max(hi0 - lo0, t_) * std::max(hi1 - lo1, t_) * std::max(hi2 - lo2, t_);
  }

  // The exact best rotation about axis n (any orthonormal u, v completing it): the 2D
  // minimum-area rectangle of the projection onto span(u, v). Returns [a, n x a, n].
  Matrix3d bestAboutAxis(const Vector3d& n, const Vector3d& u, const Vector3d& v) {
    proj_.resize(static_cast<std::size_t>(s_.cols()));
    for (Eigen::Index i = 0; i < s_.cols(); ++i)
      proj_[static_cast<std::size_t>(i)] = Vector2d(u.dot(s_.col(i)), v.dot(s_.col(i)));
    const Vector2d e = minAreaRectAxis(convexHull2d(&proj_), t_);
    Matrix3d R;
    const Vector3d a = (e.x() * u + e.y() * v).normalized();
    R.col(0) = a;
    R.col(1) = n.cross(a).normalized();
    R.col(2) = n;
    return R;
  }

  Matrix3d bestAboutAxis(const Vector3d& n_in) {
    const Vector3d n = n_in.normalized();
    Eigen::Index k = 0;
    n.cwiseAbs().minCoeff(&k);
    const Vector3d u = (Vector3d::Unit(k) - n * n(k)).normalized();
    return bestAboutAxis(n, u, n.cross(u));
  }

 private:
  const Matrix3Xd& s_;
  double t_;
  std::vector<Vector2d> proj_;
};

Matrix3d orthonormalized(const Matrix3d& R) { return Eigen::Quaterniond(R).normalized().toRotationMatrix(); }

// Local refinement: alternate exact 1D minimisation about each box axis with a pattern search over
// small rotations (13 axes: box axes, face and body diagonals, both signs), shrinking the step
// when no move improves. Only strict improvements are accepted, so the result is never worse
// than the start.
void refine(VolumeObjective& objective, Matrix3d* R, double* value) {
  static const std::array<Vector3d, 13> kAxes = [] {
    std::array<Vector3d, 13> axes;
    int k = 0;
    for (int i = 0; i < 3; ++i) axes[static_cast<std::size_t>(k++)] = Vector3d::Unit(i);
    for (int i = 0; i < 3; ++i) {
      const int j = (i + 1) % 3;
      axes[static_cast<std::size_t>(k++)] = (Vector3d::Unit(i) + Vector3d::Unit(j)).normalized();
      axes[static_cast<std::size_t>(k++)] = (Vector3d::Unit(i) - Vector3d::Unit(j)).normalized();
    }
    for (double sy : {1.0, -1.0})
      for (double sz : {1.0, -1.0}) axes[static_cast<std::size_t>(k++)] = Vector3d(1.0, sy, sz).normalized();
    return axes;
  }();
  constexpr double kImprove = 1e-12;  // relative; below this a move is rounding, not progress
  double step0 = 0.03;
  for (int round = 0; round < 8; ++round) {
    bool improved = false;
    for (int sweep = 0; sweep < 4; ++sweep) {
      bool swept = false;
      for (int k = 0; k < 3; ++k) {
        const Matrix3d cand = objective.bestAboutAxis(R->col(k), R->col((k + 1) % 3), R->col((k + 2) % 3));
        const double f = objective(cand);
        if (f < *value * (1.0 - kImprove)) *R = cand, *value = f, swept = improved = true;
      }
      if (!swept) break;
    }
    bool moved = false;
    for (double step = step0; step > 1e-5; step *= 0.3) {
      for (bool again = true; again;) {
        again = false;
        for (const auto& axis : kAxes)
          for (double sign : {1.0, -1.0}) {
            const Matrix3d cand = *R * Eigen::AngleAxisd(sign * step, axis).toRotationMatrix();
            const double f = objective(cand);
            if (f < *value * (1.0 - kImprove)) {
              *R = cand, *value = f, again = moved = improved = true;
            }
          }
      }
    }
    if (!moved) break;
    step0 = 0.003;  // later rounds polish around an already good rotation
  }
  *R = orthonormalized(*R);
  *value = objective(*R);
}

struct Candidate {
  Matrix3d R;
  double value;
};

// The search evaluates the volume over its support thousands of times: the hull's vertices, a
// few hundred for a fused object (325 at most in the bundled scenes). A smooth convex surface
// without noise makes nearly every point a vertex (20 us per point for a sampled sphere), and a
// hull that failed leaves every point; past kMaxSupport, an even subsample of them steers the
// search. It only chooses the rotation: the box is still measured over every point
// (assembleBox), so containment holds, and the volume can only grow by the subsample's gaps. The
// subsample is taken in lexicographic order of the coordinates, so that it does not depend on the
// order of the input points.
constexpr std::size_t kMaxSupport = 4096;

// Minimum-volume rotation for a solid point set (centred) given its hull.
Matrix3d minVolumeRotation(const Matrix3Xd& centred, const Hull3& hull, const Matrix3d& R_pca, double t) {
  std::vector<Eigen::Index> chosen;
  if (hull.complete) {
    chosen.assign(hull.vertices.begin(), hull.vertices.end());
  } else {
    chosen.resize(static_cast<std::size_t>(centred.cols()));  // no hull: every point
    for (std::size_t i = 0; i < chosen.size(); ++i) chosen[i] = static_cast<Eigen::Index>(i);
  }
  if (chosen.size() > kMaxSupport) {
    std::sort(chosen.begin(), chosen.end(), [&](Eigen::Index a, Eigen::Index b) {
      return std::make_tuple(centred(0, a), centred(1, a), centred(2, a), a) <
             std::make_tuple(centred(0, b), centred(1, b), centred(2, b), b);
    });
    const std::size_t stride = (chosen.size() + kMaxSupport - 1) / kMaxSupport;
    std::size_t kept = 0;
    for (std::size_t i = 0; i < chosen.size(); i += stride) chosen[kept++] = chosen[i];
    chosen.resize(kept);
  }
  Matrix3Xd support(3, static_cast<Eigen::Index>(chosen.size()));
  for (std::size_t j = 0; j < chosen.size(); ++j) support.col(static_cast<Eigen::Index>(j)) = centred.col(chosen[j]);
  VolumeObjective objective(support, t);
  std::vector<Candidate> candidates;
  auto add = [&](const Matrix3d& R) { candidates.push_back({R, objective(R)}); };
  add(R_pca);  // so the result is never larger than the PCA box
  for (int k = 0; k < 3; ++k) add(objective.bestAboutAxis(R_pca.col(k)));

  // hull face normals clustered by direction (either sign), largest faces first; each cluster
  // offers its largest face (flush with a hull face) and its area-weighted mean direction (for a
  // noisy flat side made of many small facets). The count is bounded so that the cost stays
  // O(|S| log |S|) times a constant.
  if (hull.complete) {
    std::vector<std::size_t> order(hull.face_normals.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return hull.face_areas[a] > hull.face_areas[b] || (hull.face_areas[a] == hull.face_areas[b] && a < b);
    });
    constexpr std::size_t kMaxClusters = 12;
    const double cos_merge = std::cos(4.0 * kPi / 180.0);
    std::vector<Vector3d> seeds, sums;
    for (std::size_t i : order) {
      const Vector3d& nrm = hull.face_normals[i];
      bool merged = false;
      for (std::size_t c = 0; c < seeds.size() && !merged; ++c) {
        const double cosine = seeds[c].dot(nrm);
        if (std::abs(cosine) >= cos_merge) {
          sums[c] += (cosine > 0 ? 1.0 : -1.0) * hull.face_areas[i] * nrm;
          merged = true;
        }
      }
      if (!merged && seeds.size() < kMaxClusters) {
        seeds.push_back(nrm);
        sums.push_back(hull.face_areas[i] * nrm);
      }
    }
    for (std::size_t c = 0; c < seeds.size(); ++c) {
      add(objective.bestAboutAxis(seeds[c]));
      if (sums[c].norm() > 0 && (sums[c].normalized() - seeds[c]).norm() > 1e-6) add(objective.bestAboutAxis(sums[c]));
    }
  }

  // refine the best few distinct starts (distinct: volumes differ by more than 1e-6 relative)
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.value < b.value; });
  constexpr int kStarts = 2;
  Candidate best = candidates.front();
  int started = 0;
  double last = -kInf;
  for (const auto& c : candidates) {
    if (started == kStarts) break;
    if (c.value <= last * (1.0 + 1e-6)) continue;
    last = c.value;
    ++started;
    Candidate r = c;
    refine(objective, &r.R, &r.value);
    if (r.value < best.value) best = r;
  }
  return orthonormalized(best.R);
}

// R for a line: the direction, completed by the base axis least aligned with it.
Matrix3d lineRotation(const Vector3d& direction) {
  Eigen::Index k = 0;
  direction.cwiseAbs().minCoeff(&k);
  const Vector3d u = (Vector3d::Unit(k) - direction * direction(k)).normalized();
  Matrix3d R;
  R << direction, u, direction.cross(u);
  return R;
}

// the covariance axes (right-handed), of centred points
Matrix3d pcaRotation(const Matrix3Xd& centred) {
  Matrix3d covariance = Matrix3d::Zero();
  for (Eigen::Index i = 0; i < centred.cols(); ++i) covariance.noalias() += centred.col(i) * centred.col(i).transpose();
  Eigen::SelfAdjointEigenSolver<Matrix3d> solver(covariance);
  Matrix3d R = solver.eigenvectors();
  if (solver.info() != Eigen::Success || !R.allFinite()) return Matrix3d::Identity();
  if (R.determinant() < 0) R.col(2) = -R.col(2);
  return orthonormalized(R);
}

// The box itself: extents of every point along R's columns (this is what makes containment hold),
// then thickness, then margin.
OrientedBox assembleBox(const Matrix3Xd& centred, const Vector3d& origin, const Matrix3d& R, double t, double margin) {
  Vector3d lo = Vector3d::Constant(kInf), hi = Vector3d::Constant(-kInf);
  for (Eigen::Index i = 0; i < centred.cols(); ++i) {
    const Vector3d q = R.transpose() * centred.col(i);
    lo = lo.cwiseMin(q);
    hi = hi.cwiseMax(q);
  }
  OrientedBox box;
  box.R_base_box = R;
  box.center_base = origin + R * (0.5 * (lo + hi));
  box.size_m = (hi - lo).cwiseMax(t).array() + 2.0 * margin;
  return box;
}

bool finiteRotation(const Matrix3d& R) {
  return R.allFinite() && (R.transpose() * R - Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-6 &&
         R.determinant() > 0;
}

Diagnostic error(std::string key, std::string message) {
  Diagnostic d;
  d.key = std::move(key);
  d.message = std::move(message);
  return d;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

double OrientedBox::volume() const { return size_m.prod(); }

bool OrientedBox::contains(const Eigen::Vector3d& p_base, double tolerance_m) const {
  const Vector3d q = R_base_box.transpose() * (p_base - center_base);
  return (q.cwiseAbs().array() <= 0.5 * size_m.array() + tolerance_m).all();
}

std::array<Eigen::Vector3d, 8> OrientedBox::corners() const {
  std::array<Vector3d, 8> out;
  for (int k = 0; k < 8; ++k) {
    const Vector3d s((k & 1) ? 0.5 : -0.5, (k & 2) ? 0.5 : -0.5, (k & 4) ? 0.5 : -0.5);
    out[static_cast<std::size_t>(k)] = center_base + R_base_box * s.cwiseProduct(size_m);
  }
  return out;
}

const char* toString(BoxMethod method) {
  switch (method) {
    case BoxMethod::kMinVolume: return "min_volume";
    case BoxMethod::kGravityAligned: return "gravity_aligned";
    case BoxMethod::kPca: return "pca";
  }
  return "unknown";
}

void canonicalizeAxes(OrientedBox* box, const Eigen::Matrix3d& R_reference) {
  if (box == nullptr) return;
  // R' = R P for a signed permutation P with det +1 (24 of them, the box's own symmetries up to
  // relabelling); closeness ||R_ref - R'||_F^2 = 6 - 2 trace(R_ref^T R'), so maximise the trace.
  const Matrix3d M = R_reference.transpose() * box->R_base_box;  // M(j, i) = ref_j . axis_i
  static const int kPerms[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  static const int kParity[6] = {1, 1, 1, -1, -1, -1};
  const double current = M.trace();
  double best = current;
  int best_perm = 0;
  Vector3d best_sign = Vector3d::Ones();
  for (int p = 0; p < 6; ++p)
    for (int s = 0; s < 8; ++s) {
      const Vector3d sign((s & 1) ? -1.0 : 1.0, (s & 2) ? -1.0 : 1.0, (s & 4) ? -1.0 : 1.0);
      if (kParity[p] * sign.prod() < 0) continue;
      double score = 0.0;
      for (int j = 0; j < 3; ++j) score += sign(j) * M(j, kPerms[p][j]);
      // strictly closer by more than rounding: keeps the call idempotent and ties stable
      if (score > best + 1e-12) {
        best = score, best_perm = p, best_sign = sign;
      }
    }
  const Matrix3d R = box->R_base_box;
  const Vector3d size = box->size_m;
  for (int j = 0; j < 3; ++j) {
    box->R_base_box.col(j) = best_sign(j) * R.col(kPerms[best_perm][j]);
    box->size_m(j) = size(kPerms[best_perm][j]);
  }
}

OrientedBox pcaBox(const Eigen::Ref<const Eigen::Matrix3Xd>& points_base) {
  if (points_base.cols() == 0 || !points_base.allFinite()) return OrientedBox{};
  const Vector3d origin = points_base.rowwise().mean();
  const Matrix3Xd centred = points_base.colwise() - origin;
  OrientedBox box = assembleBox(centred, origin, pcaRotation(centred), 0.0, 0.0);
  canonicalizeAxes(&box);
  return box;
}

Result<OrientedBox> fitBox(const Eigen::Ref<const Eigen::Matrix3Xd>& points_base, const BoxFitOptions& options) {
  Diagnostics errors;
  if (!(std::isfinite(options.min_thickness_m) && options.min_thickness_m >= 0))
    errors.push_back(error("options.min_thickness_m", "must be finite and >= 0, got " + std::to_string(options.min_thickness_m)));
  if (!(std::isfinite(options.margin_m) && options.margin_m >= 0))
    errors.push_back(error("options.margin_m", "must be finite and >= 0, got " + std::to_string(options.margin_m)));
  if (!(options.up_base.allFinite() && options.up_base.norm() > 1e-12))
    errors.push_back(error("options.up_base", "must be a finite non-zero vector"));
  if (!finiteRotation(options.R_reference_base))
    errors.push_back(error("options.R_reference_base", "must be a rotation (orthonormal, det +1)"));
  const Eigen::Index n = points_base.cols();
  if (n == 0) errors.push_back(error("points_base", "no points"));
  Eigen::Index bad = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (!points_base.col(i).allFinite()) {
      if (bad++ == 0)
        errors.push_back(error("points_base[" + std::to_string(i) + "]", "non-finite point"));
    }
  if (bad > 1) errors.back().message += " (" + std::to_string(bad) + " non-finite points in total)";
  if (!errors.empty()) return errors;

  const double t = options.min_thickness_m;
  const Vector3d origin = points_base.rowwise().mean();  // centring keeps the search well conditioned
  const Matrix3Xd centred = points_base.colwise() - origin;
  const Matrix3d R_pca = pcaRotation(centred);
  Matrix3d R = Matrix3d::Identity();
  switch (options.method) {
    case BoxMethod::kPca:
      R = R_pca;
      break;
    case BoxMethod::kGravityAligned: {
      // volume = area of the footprint x height along up, and the height does not depend on the
      // rotation about up: the exact 2D minimum-area rectangle is the exact answer
      VolumeObjective objective(centred, t);
      R = orthonormalized(objective.bestAboutAxis(options.up_base));
      break;
    }
    case BoxMethod::kMinVolume: {
      const Hull3 hull = convexHull3d(centred);
      if (hull.dimension == 0) {
        R = Matrix3d::Identity();
      } else if (hull.dimension == 1) {
        R = lineRotation(hull.line_direction);
      } else if (hull.dimension == 2) {
        // planar: the normal is one axis (zero extent), the in-plane rectangle is exact in 2D
        VolumeObjective objective(centred, t);
        R = orthonormalized(objective.bestAboutAxis(hull.plane_normal));
      } else {
        R = minVolumeRotation(centred, hull, R_pca, t);
      }
      break;
    }
  }
  OrientedBox box = assembleBox(centred, origin, R, t, options.margin_m);
  if (options.method == BoxMethod::kMinVolume) {
    // the search compared volumes on hull vertices; on all points, PCA can still never win
    const OrientedBox pca = assembleBox(centred, origin, R_pca, t, options.margin_m);
    if (pca.volume() < box.volume()) box = pca;
  }
  canonicalizeAxes(&box, options.R_reference_base);
  return box;
}

}  // namespace tangent::perception
