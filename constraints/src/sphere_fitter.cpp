#include "tangent/constraints/sphere_fitter.hpp"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <thread>

#include "tangent/core/parallel_for.hpp"
#include "tangent/core/yaml_reader.hpp"
#include <random>

namespace tangent::constraints {
namespace {

using Vec = Eigen::Vector3d;
using Tri = std::array<Vec, 3>;

// ---- minimum enclosing ball ------------------------------------------------------------

// smallest ball with all of `boundary` (1-4 points) on its surface; degenerate sets fall back
// to the ball of the two farthest points
Sphere ballOn(const std::vector<Vec>& b) {
  if (b.empty()) return {Vec::Zero(), -1};
  if (b.size() == 1) return {b[0], 0};
  auto twoPoint = [](const Vec& p, const Vec& q) { return Sphere{(p + q) / 2, (p - q).norm() / 2}; };
  if (b.size() == 2) return twoPoint(b[0], b[1]);
  // circumcentre c = b0 + sum_i x_i (b_i - b0) with (b_i - b0).(c - b0) = |b_i - b0|^2 / 2
  const int n = static_cast<int>(b.size()) - 1;
  Eigen::MatrixXd A(n, n);
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) {
    const Vec di = b[static_cast<std::size_t>(i + 1)] - b[0];
    for (int j = 0; j < n; ++j) A(i, j) = di.dot(b[static_cast<std::size_t>(j + 1)] - b[0]);
    rhs[i] = di.squaredNorm() / 2;
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(A);
  if (lu.rank() < n) {
    Sphere best{b[0], 0};
    for (std::size_t i = 0; i < b.size(); ++i)
      for (std::size_t j = i + 1; j < b.size(); ++j) {
        const Sphere s = twoPoint(b[i], b[j]);
        if (s.radius_m > best.radius_m) best = s;
      }
    return best;
  }
  const Eigen::VectorXd x = lu.solve(rhs);
  Vec c = b[0];
  for (int i = 0; i < n; ++i) c += x[i] * (b[static_cast<std::size_t>(i + 1)] - b[0]);
  return {c, (c - b[0]).norm()};
}

bool outside(const Sphere& s, const Vec& p) {
  return s.radius_m < 0 || (p - s.center_link_m).norm() > s.radius_m * (1 + 1e-12) + 1e-15;
}

// Gärtner's move-to-front Welzl on a vector: recursion depth is bounded by the boundary size
// (<= 4); a point found outside moves to the front, so the hard points are tried first.
Sphere mtf(std::vector<Vec>& points, std::size_t end, std::vector<Vec>& boundary) {
  Sphere s = ballOn(boundary);
  if (boundary.size() == 4) return s;
  for (std::size_t i = 0; i < end; ++i) {
    if (!outside(s, points[i])) continue;
    boundary.push_back(points[i]);
    s = mtf(points, i, boundary);
    boundary.pop_back();
    std::rotate(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(i),
                points.begin() + static_cast<std::ptrdiff_t>(i) + 1);
  }
  return s;
}

// ---- the cover of one mesh ---------------------------------------------------------------

std::vector<Tri> subdivide(const TriangleMesh& mesh, double max_edge) {
  std::vector<Tri> out;
  std::vector<Tri> stack;
  for (const auto& t : mesh.triangles) {
    stack.push_back({mesh.vertices[static_cast<std::size_t>(t[0])], mesh.vertices[static_cast<std::size_t>(t[1])],
                     mesh.vertices[static_cast<std::size_t>(t[2])]});
    while (!stack.empty()) {
      const Tri tri = stack.back();
      stack.pop_back();
      const double longest = std::max({(tri[0] - tri[1]).norm(), (tri[1] - tri[2]).norm(), (tri[2] - tri[0]).norm()});
      if (longest <= max_edge) {
        out.push_back(tri);
        continue;
      }
      const Vec a = (tri[0] + tri[1]) / 2, b = (tri[1] + tri[2]) / 2, c = (tri[2] + tri[0]) / 2;
      stack.push_back({tri[0], a, c});
      stack.push_back({a, tri[1], b});
      stack.push_back({c, b, tri[2]});
      stack.push_back({a, b, c});
    }
  }
  return out;
}

double farthest(const Tri& t, const Vec& c) {
  return std::max({(t[0] - c).norm(), (t[1] - c).norm(), (t[2] - c).norm()});
}

// spheres = minimum enclosing balls of the triangles assigned to them (empty ones dropped)
std::vector<Sphere> ballsOf(const std::vector<Tri>& tris, const std::vector<int>& owner, int count,
                            std::vector<int>* remap) {
  std::vector<std::vector<Vec>> pts(static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < tris.size(); ++i)
    for (const Vec& v : tris[i]) pts[static_cast<std::size_t>(owner[i])].push_back(v);
  std::vector<Sphere> out;
  remap->assign(static_cast<std::size_t>(count), -1);
  for (int k = 0; k < count; ++k) {
    if (pts[static_cast<std::size_t>(k)].empty()) continue;
    (*remap)[static_cast<std::size_t>(k)] = static_cast<int>(out.size());
    out.push_back(minimumEnclosingBall(pts[static_cast<std::size_t>(k)]));
  }
  return out;
}

double cubeSum(const std::vector<Sphere>& s) {
  double v = 0;
  for (const auto& x : s) v += x.radius_m * x.radius_m * x.radius_m;
  return v;
}

}  // namespace

Sphere minimumEnclosingBall(const std::vector<Vec>& points) {
  if (points.empty()) return {Vec::Zero(), 0};
  // a fixed shuffle keeps the expected linear time and the result deterministic (a small
  // xorshift instead of mt19937 + uniform_int_distribution, which dominated the run time)
  std::vector<Vec> shuffled = points;
  std::uint64_t state = 0x9E3779B97F4A7C15ull;
  for (std::size_t i = shuffled.size(); i > 1; --i) {
    state ^= state << 13;
    state ^= state >> 7;
    state ^= state << 17;
    std::swap(shuffled[i - 1], shuffled[static_cast<std::size_t>(state % i)]);
  }
  std::vector<Vec> boundary;
  Sphere s = mtf(shuffled, shuffled.size(), boundary);
  // enforce containment exactly: the radius is the true farthest distance, rounded up
  double r = 0;
  for (const Vec& p : points) r = std::max(r, (p - s.center_link_m).norm());
  s.radius_m = std::nextafter(r, std::numeric_limits<double>::infinity());
  return s;
}

namespace {

struct Prepared {
  std::vector<Tri> tris;
  std::vector<Vec> centroid;
  std::vector<double> weight;
};

Prepared prepare(const TriangleMesh& mesh, double max_edge_m) {
  Prepared p;
  p.tris = subdivide(mesh, max_edge_m);
  p.centroid.resize(p.tris.size());
  p.weight.resize(p.tris.size());
  for (std::size_t i = 0; i < p.tris.size(); ++i) {
    p.centroid[i] = (p.tris[i][0] + p.tris[i][1] + p.tris[i][2]) / 3;
    p.weight[i] = 0.5 * (p.tris[i][1] - p.tris[i][0]).cross(p.tris[i][2] - p.tris[i][0]).norm() + 1e-12;
  }
  return p;
}

// area-weighted k-means (Lloyd) of the triangle centroids from the given centres, restricted to
// the triangles in `subset`; returns the cluster of each triangle of the subset
std::vector<int> kmeans(const Prepared& p, const std::vector<std::size_t>& subset, std::vector<Vec> centres) {
  const int count = static_cast<int>(centres.size());
  std::vector<int> owner(subset.size(), 0);
  for (int it = 0; it < 15; ++it) {
    bool changed = false;
    for (std::size_t s = 0; s < subset.size(); ++s) {
      double best = std::numeric_limits<double>::infinity();
      int arg = 0;
      for (int k = 0; k < count; ++k) {
        const double d = (p.centroid[subset[s]] - centres[static_cast<std::size_t>(k)]).squaredNorm();
        if (d < best) {
          best = d;
          arg = k;
        }
      }
      changed |= owner[s] != arg;
      owner[s] = arg;
    }
    if (!changed && it > 0) break;
    std::vector<Vec> sum(static_cast<std::size_t>(count), Vec::Zero());
    std::vector<double> w(static_cast<std::size_t>(count), 0);
    for (std::size_t s = 0; s < subset.size(); ++s) {
      sum[static_cast<std::size_t>(owner[s])] += p.weight[subset[s]] * p.centroid[subset[s]];
      w[static_cast<std::size_t>(owner[s])] += p.weight[subset[s]];
    }
    for (int k = 0; k < count; ++k)
      if (w[static_cast<std::size_t>(k)] > 0) centres[static_cast<std::size_t>(k)] = sum[static_cast<std::size_t>(k)] / w[static_cast<std::size_t>(k)];
  }
  return owner;
}

// centres at area-weighted quantiles along the principal axis of `subset`
std::vector<Vec> axisQuantiles(const Prepared& p, const std::vector<std::size_t>& subset, int count) {
  Vec mean = Vec::Zero();
  double total = 0;
  for (std::size_t i : subset) {
    mean += p.weight[i] * p.centroid[i];
    total += p.weight[i];
  }
  mean /= total;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i : subset) cov += p.weight[i] * (p.centroid[i] - mean) * (p.centroid[i] - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Vec axis = eig.eigenvectors().col(2);
  // fix the eigenvector's sign so the result does not depend on the solver's choice
  if (axis[0] + 1e-3 * axis[1] + 1e-6 * axis[2] < 0) axis = -axis;
  std::vector<std::size_t> order = subset;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return p.centroid[a].dot(axis) < p.centroid[b].dot(axis); });
  std::vector<Vec> centres;
  double acc = 0;
  int next = 0;
  for (std::size_t i : order) {
    acc += p.weight[i];
    while (next < count && acc >= total * (next + 0.5) / count) {
      centres.push_back(p.centroid[i]);
      ++next;
    }
  }
  while (static_cast<int>(centres.size()) < count) centres.push_back(p.centroid[order.back()]);
  return centres;
}

struct Cover {
  std::vector<Sphere> spheres;
  std::vector<int> owner;  // sphere of each triangle
  double cost = std::numeric_limits<double>::infinity();  // sum of r^3
};

// move each triangle to the sphere that holds it deepest, shrink every sphere to the minimum
// ball of what it holds. Every triangle stays inside its sphere at every step, so no radius
// grows and the sum of r^3 never increases.
Cover refine(const Prepared& p, std::vector<int> owner, int count) {
  std::vector<int> remap;
  Cover c;
  c.spheres = ballsOf(p.tris, owner, count, &remap);
  for (auto& o : owner) o = remap[static_cast<std::size_t>(o)];
  double previous = cubeSum(c.spheres);
  for (int it = 0; it < 15; ++it) {
    for (std::size_t i = 0; i < p.tris.size(); ++i) {
      double best = c.spheres[static_cast<std::size_t>(owner[i])].radius_m -
                    farthest(p.tris[i], c.spheres[static_cast<std::size_t>(owner[i])].center_link_m);
      for (std::size_t k = 0; k < c.spheres.size(); ++k) {
        // cheap reject: the centroid alone already lies deeper than `best` allows
        const double dc = c.spheres[k].radius_m - (p.centroid[i] - c.spheres[k].center_link_m).norm();
        if (dc <= best) continue;
        const double depth = c.spheres[k].radius_m - farthest(p.tris[i], c.spheres[k].center_link_m);
        if (depth > best) {
          best = depth;
          owner[i] = static_cast<int>(k);
        }
      }
    }
    c.spheres = ballsOf(p.tris, owner, static_cast<int>(c.spheres.size()), &remap);
    for (auto& o : owner) o = remap[static_cast<std::size_t>(o)];
    const double now = cubeSum(c.spheres);
    if (now > previous * (1 - 1e-5)) break;
    previous = now;
  }
  c.owner = std::move(owner);
  c.cost = cubeSum(c.spheres);
  return c;
}

// k slabs of equal length along the principal axis: the natural cover of an elongated link,
// which k-means on surface points misses when it cuts a short, thick cylinder into sectors
std::vector<int> slabs(const Prepared& p, int k) {
  Vec mean = Vec::Zero();
  for (const Vec& c : p.centroid) mean += c;
  mean /= static_cast<double>(p.centroid.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < p.centroid.size(); ++i)
    cov += p.weight[i] * (p.centroid[i] - mean) * (p.centroid[i] - mean).transpose();
  const Vec axis = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(cov).eigenvectors().col(2);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& t : p.tris)
    for (const Vec& v : t) {
      lo = std::min(lo, v.dot(axis));
      hi = std::max(hi, v.dot(axis));
    }
  std::vector<int> owner(p.tris.size());
  for (std::size_t i = 0; i < p.tris.size(); ++i) {
    const double f = (p.centroid[i].dot(axis) - lo) / std::max(hi - lo, 1e-12);
    owner[i] = std::min(k - 1, std::max(0, static_cast<int>(f * k)));
  }
  return owner;
}

double coarseVolume(const Cover& c) { return unionVolume(c.spheres, 0.003); }

// the cover with k spheres: the best of a fresh k-means start, k slabs along the principal
// axis and splitting the largest sphere of the (k-1) cover in two, each re-optimised. Overlaps
// make the sum of r^3 a poor judge between covers, so they are compared by union volume.
Cover next(const Prepared& p, const Cover* previous, int k) {
  std::vector<std::size_t> all(p.tris.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  Cover best = refine(p, kmeans(p, all, axisQuantiles(p, all, k)), k);
  double best_volume = coarseVolume(best);
  {
    Cover slab = refine(p, slabs(p, k), k);
    const double v = coarseVolume(slab);
    if (v < best_volume) {
      best = std::move(slab);
      best_volume = v;
    }
  }
  if (previous && !previous->spheres.empty()) {
    std::size_t largest = 0;
    for (std::size_t s = 0; s < previous->spheres.size(); ++s)
      if (previous->spheres[s].radius_m > previous->spheres[largest].radius_m) largest = s;
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < p.tris.size(); ++i)
      if (previous->owner[i] == static_cast<int>(largest)) members.push_back(i);
    if (members.size() >= 2) {
      const std::vector<int> halves = kmeans(p, members, axisQuantiles(p, members, 2));
      std::vector<int> owner = previous->owner;
      const int fresh = static_cast<int>(previous->spheres.size());
      for (std::size_t m = 0; m < members.size(); ++m)
        if (halves[m] == 1) owner[members[m]] = fresh;
      Cover split = refine(p, owner, fresh + 1);
      if (coarseVolume(split) < best_volume) best = std::move(split);
    }
  }
  return best;
}

}  // namespace

std::vector<std::vector<Sphere>> fitMeshSeries(const TriangleMesh& mesh, int max_count, double max_edge_m) {
  const Prepared p = prepare(mesh, max_edge_m);
  std::vector<std::vector<Sphere>> out;
  if (p.tris.empty()) return out;
  Cover previous;
  for (int k = 1; k <= max_count; ++k) {
    Cover c = next(p, k > 1 ? &previous : nullptr, k);
    out.push_back(c.spheres);
    previous = std::move(c);
  }
  return out;
}

std::vector<Sphere> fitMesh(const TriangleMesh& mesh, int count, double max_edge_m) {
  auto series = fitMeshSeries(mesh, count, max_edge_m);
  return series.empty() ? std::vector<Sphere>{} : series.back();
}

double unionVolume(const std::vector<Sphere>& spheres, double voxel_m) {
  if (spheres.empty()) return 0;
  Eigen::AlignedBox3d box;
  for (const auto& s : spheres) {
    box.extend(s.center_link_m - Vec::Constant(s.radius_m));
    box.extend(s.center_link_m + Vec::Constant(s.radius_m));
  }
  const Eigen::Array3i n = ((box.max() - box.min()) / voxel_m).array().ceil().cast<int>() + 1;
  std::vector<bool> inside(static_cast<std::size_t>(n.x()) * n.y() * n.z(), false);
  std::size_t count = 0;
  for (const auto& s : spheres) {
    // only the voxels in the sphere's own bounding box
    const Eigen::Array3i lo = ((s.center_link_m - Vec::Constant(s.radius_m) - box.min()) / voxel_m).array().floor().cast<int>().max(0);
    const Eigen::Array3i hi = ((s.center_link_m + Vec::Constant(s.radius_m) - box.min()) / voxel_m).array().ceil().cast<int>().min(n - 1);
    const double r2 = s.radius_m * s.radius_m;
    for (int x = lo.x(); x <= hi.x(); ++x)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int z = lo.z(); z <= hi.z(); ++z) {
          const Vec c = box.min() + voxel_m * Vec(x + 0.5, y + 0.5, z + 0.5);
          if ((c - s.center_link_m).squaredNorm() > r2) continue;
          const std::size_t idx = (static_cast<std::size_t>(x) * n.y() + y) * n.z() + z;
          if (!inside[idx]) {
            inside[idx] = true;
            ++count;
          }
        }
  }
  return static_cast<double>(count) * voxel_m * voxel_m * voxel_m;
}

void checkCover(const TriangleMesh& mesh, const std::vector<Sphere>& spheres, double tolerance_m,
                LinkFitStats* stats, int min_samples) {
  auto gap = [&](const Vec& p) {
    double g = std::numeric_limits<double>::infinity();
    for (const auto& s : spheres) g = std::min(g, (p - s.center_link_m).norm() - s.radius_m);
    return g;
  };
  const double area = mesh.area();
  const int samples = std::max(min_samples, static_cast<int>(area / 1e-6));
  std::vector<double> cdf;
  cdf.reserve(mesh.triangles.size());
  double acc = 0;
  for (const auto& t : mesh.triangles) {
    acc += 0.5 * (mesh.vertices[static_cast<std::size_t>(t[1])] - mesh.vertices[static_cast<std::size_t>(t[0])])
                     .cross(mesh.vertices[static_cast<std::size_t>(t[2])] - mesh.vertices[static_cast<std::size_t>(t[0])])
                     .norm();
    cdf.push_back(acc);
  }
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0, 1);
  int inside = 0, total = 0;
  double worst = -std::numeric_limits<double>::infinity();
  auto visit = [&](const Vec& p) {
    const double g = gap(p);
    worst = std::max(worst, g);
    inside += g <= tolerance_m;
    ++total;
  };
  for (const auto& v : mesh.vertices) visit(v);
  for (int s = 0; s < samples && acc > 0; ++s) {
    const auto it = std::lower_bound(cdf.begin(), cdf.end(), u(rng) * acc);
    const auto& t = mesh.triangles[static_cast<std::size_t>(std::min<std::ptrdiff_t>(it - cdf.begin(), static_cast<std::ptrdiff_t>(cdf.size()) - 1))];
    double a = u(rng), b = u(rng);
    if (a + b > 1) {
      a = 1 - a;
      b = 1 - b;
    }
    const Vec& p0 = mesh.vertices[static_cast<std::size_t>(t[0])];
    visit(p0 + a * (mesh.vertices[static_cast<std::size_t>(t[1])] - p0) + b * (mesh.vertices[static_cast<std::size_t>(t[2])] - p0));
  }
  stats->coverage = total ? static_cast<double>(inside) / total : 0;
  stats->max_gap_m = worst;
}

Result<RobotFit> fitRobot(const RobotModel& model, const SphereFitOptions& options) {
  RobotFit fit;
  fit.cover.robot = model.name();
  fit.cover.source_urdf = model.urdfPath();
  fit.cover.tolerance_m = options.tolerance_m;
  // the links and their meshes
  std::vector<int> selected;
  for (const auto& name : options.links) {
    const int i = model.linkIndex(name);
    if (i < 0) return Diagnostics{{"", 0, 0, "--links", "unknown link '" + name + "'"}};
    if (model.links()[static_cast<std::size_t>(i)].geometry.empty())
      return Diagnostics{{"", 0, 0, "--links", "link '" + name + "' has no geometry"}};
    selected.push_back(i);
  }
  if (options.links.empty())
    for (std::size_t i = 0; i < model.links().size(); ++i)
      if (!model.links()[i].geometry.empty()) selected.push_back(static_cast<int>(i));
  if (selected.empty()) return Diagnostics{{model.urdfPath(), 0, 0, "", "no link has collision or visual geometry"}};
  const int budget = std::min<int>(options.max_spheres_total, static_cast<int>(selected.size()) * options.max_spheres_per_link);
  if (budget < static_cast<int>(selected.size()))
    return Diagnostics{{"", 0, 0, "--max-spheres", "needs at least one sphere per link (" + std::to_string(selected.size()) + " links)"}};

  bool any_visual = false, any_collision = false;
  std::vector<TriangleMesh> meshes;
  for (int i : selected) {
    const Link& link = model.links()[static_cast<std::size_t>(i)];
    auto mesh = linkMesh(link, &fit.warnings);
    if (!mesh) return mesh.errors();
    for (const auto& g : link.geometry) (g.collision ? any_collision : any_visual) = true;
    meshes.push_back(std::move(mesh).value());
  }
  fit.cover.source_meshes = any_visual ? (any_collision ? "collision+visual" : "visual") : "collision";

  // covers for every count, then share the budget by the largest drop in union volume
  const int max_k = options.max_spheres_per_link;
  std::vector<std::vector<std::vector<Sphere>>> candidates(selected.size());
  std::vector<std::vector<double>> volume(selected.size());
  // links are independent: fit them on all cores; each result depends only on its own link,
  // so the output is the same whatever the scheduling
  {
    std::atomic<std::size_t> done{0};
    std::mutex progress_mutex;
    const unsigned threads = std::max(1u, std::min<unsigned>(std::thread::hardware_concurrency(), 8));
    parallelFor(selected.size(), static_cast<int>(threads), [&](std::size_t l) {
      candidates[l] = fitMeshSeries(meshes[l], max_k, options.max_edge_m);
      for (const auto& spheres : candidates[l]) volume[l].push_back(unionVolume(spheres, options.voxel_m));
      if (options.progress) {
        std::lock_guard<std::mutex> lock(progress_mutex);
        options.progress(static_cast<int>(done++), static_cast<int>(selected.size()),
                         model.links()[static_cast<std::size_t>(selected[l])].name);
      }
    });
  }
  std::vector<int> chosen(selected.size(), 1);  // counts, index chosen-1 into candidates
  // best volume so far for each link with up to `c` spheres (a larger count may fit worse)
  auto bestUpTo = [&](std::size_t l, int c) {
    int best = 1;
    for (int k = 1; k <= c; ++k)
      if (volume[l][static_cast<std::size_t>(k - 1)] < volume[l][static_cast<std::size_t>(best - 1)]) best = k;
    return best;
  };
  // greedy: the step (one or more spheres on one link) with the largest volume drop per sphere;
  // looking ahead matters because a count can fit worse than the one before it
  int used = static_cast<int>(selected.size());
  while (used < budget) {
    double gain = 0;
    std::size_t pick = selected.size();
    int step = 0;
    for (std::size_t l = 0; l < selected.size(); ++l) {
      const double now = volume[l][static_cast<std::size_t>(bestUpTo(l, chosen[l]) - 1)];
      for (int c = chosen[l] + 1; c <= max_k && c - chosen[l] <= budget - used; ++c) {
        const double per_sphere = (now - volume[l][static_cast<std::size_t>(c - 1)]) / (c - chosen[l]);
        if (per_sphere > gain) {
          gain = per_sphere;
          pick = l;
          step = c - chosen[l];
        }
      }
    }
    if (pick == selected.size()) break;
    chosen[pick] += step;
    used += step;
  }
  for (std::size_t l = 0; l < selected.size(); ++l) {
    const int k = bestUpTo(l, chosen[l]);
    const auto& spheres = candidates[l][static_cast<std::size_t>(k - 1)];
    const Link& link = model.links()[static_cast<std::size_t>(selected[l])];
    fit.cover.links.push_back({link.name, spheres});
    LinkFitStats s;
    s.link = link.name;
    s.spheres = static_cast<int>(spheres.size());
    s.triangles = static_cast<int>(meshes[l].triangles.size());
    s.open_edges = meshes[l].openEdges();
    s.union_volume_m3 = volume[l][static_cast<std::size_t>(k - 1)];
    s.mesh_volume_m3 = meshes[l].volume();
    checkCover(meshes[l], spheres, options.tolerance_m, &s);
    fit.stats.push_back(s);
  }
  fit.cover.stats = fit.stats;
  return fit;
}

}  // namespace tangent::constraints

namespace tangent::constraints {

Result<std::vector<LinkCoverStats>> scoreCover(const RobotModel& model, const SphereCover& cover,
                                               const SphereFitOptions& options) {
  std::vector<LinkCoverStats> out;
  for (const auto& ls : cover.links) {
    const int i = model.linkIndex(ls.link);
    if (i < 0) return Diagnostics{{"", 0, 0, "links", "link '" + ls.link + "' of the cover is not in the robot"}};
    std::vector<std::string> ignored;
    auto mesh = linkMesh(model.links()[static_cast<std::size_t>(i)], &ignored);
    if (!mesh) return mesh.errors();
    LinkCoverStats s;
    s.link = ls.link;
    s.spheres = static_cast<int>(ls.spheres.size());
    s.triangles = static_cast<int>(mesh->triangles.size());
    s.open_edges = mesh->openEdges();
    s.union_volume_m3 = unionVolume(ls.spheres, options.voxel_m);
    s.mesh_volume_m3 = mesh->volume();
    checkCover(*mesh, ls.spheres, options.tolerance_m, &s);
    out.push_back(s);
  }
  return out;
}

Result<SphereCover> coverFromUrdfSpheres(const std::string& urdf_path) {
  Diagnostics errors;
  auto text = detail::readTextFile(urdf_path, &errors);
  if (!text) return errors;
  const auto urdf = urdf::parseURDF(*text);
  if (!urdf) return Diagnostics{{urdf_path, 0, 0, "", "invalid URDF"}};
  SphereCover cover;
  cover.robot = urdf->getName();
  cover.source_urdf = urdf_path;
  std::vector<urdf::LinkSharedPtr> links;
  urdf->getLinks(links);
  std::sort(links.begin(), links.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
  for (const auto& link : links) {
    LinkSpheres ls{link->name, {}};
    for (const auto& c : link->collision_array) {
      if (!c || !c->geometry || c->geometry->type != urdf::Geometry::SPHERE) continue;
      const auto& p = c->origin.position;
      ls.spheres.push_back({Vec(p.x, p.y, p.z), static_cast<const urdf::Sphere&>(*c->geometry).radius});
    }
    if (!ls.spheres.empty()) cover.links.push_back(ls);
  }
  if (cover.links.empty()) return Diagnostics{{urdf_path, 0, 0, "", "no <collision><sphere> elements"}};
  return cover;
}

}  // namespace tangent::constraints
