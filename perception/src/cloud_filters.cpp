// The cleaning and plane stages of the pipeline: voxel grid, statistical outlier removal,
// RANSAC table plane. (These replaced PCL's VoxelGrid-like sort, StatisticalOutlierRemoval and
// SACSegmentation, with the same definitions: see each function.)

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include "tangent/perception/pipeline.hpp"

namespace tangent::perception {
namespace {

using Cell = std::array<std::int64_t, 3>;

// std::array's == is a memcmp call; these keys are compared for every point
bool sameCell(const Cell& a, const Cell& b) { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }

std::size_t hashCell(const Cell& c) {
  std::uint64_t h = static_cast<std::uint64_t>(c[0]) * 0x9E3779B97F4A7C15ull ^
                    static_cast<std::uint64_t>(c[1]) * 0xC2B2AE3D27D4EB4Full ^
                    static_cast<std::uint64_t>(c[2]) * 0x165667B19E3779F9ull;
  return static_cast<std::size_t>(h ^ (h >> 29));
}

// Exact k nearest neighbours on a uniform grid of cells of `cell_m`: the query's cell, then
// shells of cells around it, until the k-th distance found is within the shell radius (every
// unvisited point is at least radius away). The centroids of a voxel grid are about one per voxel,
// so with cells of 2.5 voxels nearly every query ends after the first shell (27 cells); PCL's
// k-d tree (one build per object plus a tree descent per query) cost most of the cleaning stage.
// The points are copied in cell order, so a cell's points are contiguous.
class GridKnn {
 public:
  GridKnn(const Eigen::Matrix3Xd& points, double cell_m) : cell_m_(cell_m) {
    const Eigen::Index n = points.cols();
    cells_.resize(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) cells_[static_cast<std::size_t>(i)] = cellOf(points.col(i));
    // points grouped by cell: sorted by cell, then one hash entry per occupied cell
    order_.resize(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) order_[static_cast<std::size_t>(i)] = i;
    std::sort(order_.begin(), order_.end(), [&](Eigen::Index a, Eigen::Index b) {
      return cells_[static_cast<std::size_t>(a)] < cells_[static_cast<std::size_t>(b)];
    });
    sorted_.resize(3, n);
    for (Eigen::Index j = 0; j < n; ++j) sorted_.col(j) = points.col(order_[static_cast<std::size_t>(j)]);
    // the table is sized by the occupied cells (several points each), at most half full
    std::size_t occupied = 0;
    for (std::size_t k = 0; k < order_.size(); ++k)
      occupied += k == 0 || !sameCell(cellAt(k), cellAt(k - 1)) ? 1u : 0u;
    capacity_ = 16;
    while (capacity_ < 2 * occupied) capacity_ *= 2;
    table_.assign(capacity_, Range{});
    for (std::size_t k = 0; k < order_.size();) {
      const Cell& c = cellAt(k);
      std::size_t end = k;
      while (end < order_.size() && sameCell(cellAt(end), c)) ++end;
      std::size_t slot = hashCell(c) & (capacity_ - 1);
      while (table_[slot].count > 0) slot = (slot + 1) & (capacity_ - 1);
      table_[slot] = Range{c, k, end - k};
      k = end;
    }
    lo_ = hi_ = cells_.empty() ? Cell{0, 0, 0} : cells_[0];
    for (const Cell& c : cells_)
      for (int a = 0; a < 3; ++a) {
        lo_[static_cast<std::size_t>(a)] = std::min(lo_[static_cast<std::size_t>(a)], c[static_cast<std::size_t>(a)]);
        hi_[static_cast<std::size_t>(a)] = std::max(hi_[static_cast<std::size_t>(a)], c[static_cast<std::size_t>(a)]);
      }
  }

  // The k smallest squared distances from point `query` (itself included: distance 0), in the
  // first k entries of *candidates, in no particular order. Every point of a shell of cells is a
  // candidate; the k smallest are selected once per shell (nth_element), not kept sorted on the
  // way (which was a dependent chain of swaps per accepted candidate).
  void search(Eigen::Index query, std::size_t k, std::vector<double>* candidates) const {
    candidates->clear();
    const Eigen::Vector3d q = sorted_.col(position(query));
    const Cell& centre = cells_[static_cast<std::size_t>(query)];
    std::int64_t reach = 0;  // how far the cloud extends from the centre cell, in cells
    for (std::size_t a = 0; a < 3; ++a) reach = std::max({reach, centre[a] - lo_[a], hi_[a] - centre[a]});
    // the first pass takes the centre cell and its first shell at once
    for (std::int64_t r = std::min<std::int64_t>(1, reach), inner = -1; r <= reach; inner = r, ++r) {
      for (std::int64_t dx = -r; dx <= r; ++dx)
        for (std::int64_t dy = -r; dy <= r; ++dy)
          for (std::int64_t dz = -r; dz <= r; ++dz) {
            if (std::max({std::abs(dx), std::abs(dy), std::abs(dz)}) <= inner) continue;  // seen
            const Range* range = find(Cell{centre[0] + dx, centre[1] + dy, centre[2] + dz});
            if (!range) continue;
            for (std::size_t j = range->begin; j < range->begin + range->count; ++j)
              candidates->push_back((sorted_.col(static_cast<Eigen::Index>(j)) - q).squaredNorm());
          }
      if (candidates->size() < k) continue;
      std::nth_element(candidates->begin(), candidates->begin() + static_cast<std::ptrdiff_t>(k - 1),
                       candidates->end());
      // every point not yet visited is at least r cells away
      const double radius = static_cast<double>(r) * cell_m_;
      if ((*candidates)[k - 1] <= radius * radius || r == reach) return;
    }
  }

  // For every point, the sum of the square roots of the k smallest squared distances that
  // search() finds, into (*sums)[point]. Queries go cell by cell, so the 27 cells around a cell
  // are looked up once for all its points; and only the candidates within one cell width are
  // kept: every point that close is in those cells, so when there are k of them they hold the k
  // nearest (search()'s first-shell answer, from a third of its candidates). Otherwise search().
  void sumsOfNearest(std::size_t k, std::vector<double>* sums) const {
    sums->assign(order_.size(), 0.0);
    std::vector<const Range*> block;
    std::vector<double> near, fallback;
    const double within = cell_m_ * cell_m_;
    for (std::size_t begin = 0; begin < order_.size();) {
      const Cell& c = cellAt(begin);
      std::size_t end = begin;
      while (end < order_.size() && sameCell(cellAt(end), c)) ++end;
      block.clear();
      for (std::int64_t dx = -1; dx <= 1; ++dx)
        for (std::int64_t dy = -1; dy <= 1; ++dy)
          for (std::int64_t dz = -1; dz <= 1; ++dz)
            if (const Range* range = find(Cell{c[0] + dx, c[1] + dy, c[2] + dz})) block.push_back(range);
      std::size_t candidates = 0;
      for (const Range* range : block) candidates += range->count;
      if (near.size() < candidates) near.resize(candidates);
      for (std::size_t j = begin; j < end; ++j) {
        const Eigen::Vector3d q = sorted_.col(static_cast<Eigen::Index>(j));
        // every candidate is written, the count advances only for those within (no branch)
        std::size_t kept = 0;
        for (const Range* range : block)
          for (std::size_t m = range->begin; m < range->begin + range->count; ++m) {
            const double d = (sorted_.col(static_cast<Eigen::Index>(m)) - q).squaredNorm();
            near[kept] = d;
            kept += d <= within ? 1u : 0u;
          }
        const double* nearest = near.data();
        if (kept >= k) {
          std::nth_element(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k - 1),
                           near.begin() + static_cast<std::ptrdiff_t>(kept));
        } else {
          search(order_[j], k, &fallback);
          nearest = fallback.data();
        }
        double sum = 0.0;
        for (std::size_t m = 0; m < k; ++m) sum += std::sqrt(nearest[m]);
        (*sums)[static_cast<std::size_t>(order_[j])] = sum;
      }
      begin = end;
    }
  }

 private:
  struct Range {
    Cell cell{0, 0, 0};
    std::size_t begin = 0, count = 0;  // count 0: an empty slot
  };

  Cell cellOf(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d c = (p / cell_m_).array().floor();
    return {static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()), static_cast<std::int64_t>(c.z())};
  }
  // the cell of the k-th point in cell order
  const Cell& cellAt(std::size_t k) const { return cells_[static_cast<std::size_t>(order_[k])]; }
  // where point i sits in cell order
  Eigen::Index position(Eigen::Index i) const {
    const Range* range = find(cells_[static_cast<std::size_t>(i)]);
    std::size_t j = range->begin;
    while (order_[j] != i) ++j;
    return static_cast<Eigen::Index>(j);
  }
  const Range* find(const Cell& c) const {
    for (std::size_t slot = hashCell(c) & (capacity_ - 1);; slot = (slot + 1) & (capacity_ - 1)) {
      const Range& r = table_[slot];
      if (r.count == 0) return nullptr;
      if (sameCell(r.cell, c)) return &r;
    }
  }

  double cell_m_;
  std::vector<Cell> cells_;
  std::vector<Eigen::Index> order_;
  Eigen::Matrix3Xd sorted_;  // the points in cell order
  std::vector<Range> table_;
  std::size_t capacity_ = 0;
  Cell lo_{0, 0, 0}, hi_{0, 0, 0};
};

// Statistical outlier removal with PCL's definition (pcl::StatisticalOutlierRemoval, which this
// replaces): a point's score is the mean distance to its k nearest neighbours, itself excluded;
// points scoring above mean + stddev_mul * (sample standard deviation) of all scores are outliers.
// Scores are kept in float as PCL does; distances come from double coordinates (PCL's were float),
// which can only move a point whose score ties the threshold to the last bit.
std::vector<char> statisticalInliers(const Eigen::Matrix3Xd& points, int k, double stddev_mul, double cell_m) {
  const Eigen::Index n = points.cols();
  if (!(cell_m > 0)) {
    // no voxel size to go by: cells holding a few points each on average over the bounding box
    const Eigen::Vector3d extent = points.rowwise().maxCoeff() - points.rowwise().minCoeff();
    cell_m = std::cbrt(std::max(extent.prod(), 1e-18) / static_cast<double>(n)) * 2.5;
    cell_m = std::max({cell_m, extent.maxCoeff() / 1e6, 1e-9});
  }
  const GridKnn grid(points, cell_m);
  // the k + 1 nearest include the point itself at distance 0: their sum is PCL's sum over the
  // k neighbours (PCL adds in ascending order; this differs only in rounding)
  std::vector<double> sums;
  grid.sumsOfNearest(static_cast<std::size_t>(k) + 1, &sums);
  std::vector<float> scores(static_cast<std::size_t>(n));
  double sum = 0.0, sq_sum = 0.0;
  for (std::size_t i = 0; i < scores.size(); ++i) {
    const float score = static_cast<float>(sums[i] / k);
    scores[i] = score;
    sum += score;
    sq_sum += score * score;
  }
  const double count = static_cast<double>(n);
  const double mean = sum / count;
  const double stddev = std::sqrt((sq_sum - sum * sum / count) / (count - 1));
  const double threshold = mean + stddev_mul * stddev;
  std::vector<char> keep(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < keep.size(); ++i) keep[i] = scores[i] <= threshold ? 1 : 0;
  return keep;
}

}  // namespace

void cleanCloud(ObjectCloud* cloud, const PipelineOptions& options) {
  const Eigen::Matrix3Xd& raw = cloud->points_base;
  const Eigen::Index n = raw.cols();
  cloud->fit_points.resize(3, 0);
  if (n == 0) return;

  // voxel grid: one centroid per occupied voxel, the voxels in lexicographic order of their
  // integer coordinates; voxel_of[i] remembers which centroid stands for raw point i, so the
  // outlier decision on centroids carries back to the raw points (which the box must contain,
  // not only the centroids). Points are hashed into voxels (one pass), and only the occupied
  // voxels are sorted, not the points.
  std::vector<Eigen::Index> voxel_of(static_cast<std::size_t>(n));
  Eigen::Matrix3Xd centroids;
  if (options.voxel_m > 0) {
    std::vector<Cell> keys(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d c = (raw.col(i) / options.voxel_m).array().floor();
      keys[static_cast<std::size_t>(i)] = {static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()),
                                           static_cast<std::int64_t>(c.z())};
    }
    // Open addressing, at most half full; a slot holds its voxel's key and number (-1: empty).
    // The table starts small and doubles as voxels appear: there are several points per voxel, so
    // a table sized by the points was mostly empty memory, cleared and then missed in cache.
    // Neighbouring points (pixels along a row) mostly share a voxel: the previous point's voxel is
    // tried before the table.
    struct Slot {
      Cell key;
      std::int64_t voxel;
    };
    std::size_t capacity = 1024;
    std::vector<Slot> table(capacity, Slot{Cell{0, 0, 0}, -1});
    std::vector<Eigen::Index> first_points;  // one per voxel, in order of first appearance
    const auto insert = [&](const Cell& k, std::int64_t voxel) {
      std::size_t slot = hashCell(k) & (capacity - 1);
      while (table[slot].voxel >= 0) slot = (slot + 1) & (capacity - 1);
      table[slot] = Slot{k, voxel};
    };
    for (Eigen::Index i = 0; i < n; ++i) {
      const Cell& k = keys[static_cast<std::size_t>(i)];
      if (i > 0 && sameCell(k, keys[static_cast<std::size_t>(i - 1)])) {
        voxel_of[static_cast<std::size_t>(i)] = voxel_of[static_cast<std::size_t>(i - 1)];
        continue;
      }
      std::size_t slot = hashCell(k) & (capacity - 1);
      while (table[slot].voxel >= 0 && !sameCell(table[slot].key, k)) slot = (slot + 1) & (capacity - 1);
      if (table[slot].voxel < 0) {
        table[slot] = Slot{k, static_cast<std::int64_t>(first_points.size())};
        first_points.push_back(i);
        if (2 * first_points.size() > capacity) {
          capacity *= 2;
          table.assign(capacity, Slot{Cell{0, 0, 0}, -1});
          for (std::size_t v = 0; v < first_points.size(); ++v)
            insert(keys[static_cast<std::size_t>(first_points[v])], static_cast<std::int64_t>(v));
        }
        voxel_of[static_cast<std::size_t>(i)] = static_cast<Eigen::Index>(first_points.size() - 1);
      } else {
        voxel_of[static_cast<std::size_t>(i)] = static_cast<Eigen::Index>(table[slot].voxel);
      }
    }
    // voxels in lexicographic key order (deterministic, independent of the point order); the
    // keys are sorted beside their voxel numbers, not through an index into the points
    const std::size_t voxels = first_points.size();
    std::vector<Slot> order(voxels);
    for (std::size_t v = 0; v < voxels; ++v)
      order[v] = Slot{keys[static_cast<std::size_t>(first_points[v])], static_cast<std::int64_t>(v)};
    std::sort(order.begin(), order.end(), [](const Slot& a, const Slot& b) { return a.key < b.key; });
    std::vector<Eigen::Index> rank(voxels);
    for (std::size_t r = 0; r < voxels; ++r)
      rank[static_cast<std::size_t>(order[r].voxel)] = static_cast<Eigen::Index>(r);
    // sums in the order of the raw points, as before
    Eigen::Matrix3Xd sums = Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(voxels));
    std::vector<int> counts(voxels, 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      Eigen::Index& v = voxel_of[static_cast<std::size_t>(i)];
      v = rank[static_cast<std::size_t>(v)];
      sums.col(v) += raw.col(i);
      ++counts[static_cast<std::size_t>(v)];
    }
    centroids.resize(3, static_cast<Eigen::Index>(voxels));
    for (std::size_t v = 0; v < voxels; ++v)
      centroids.col(static_cast<Eigen::Index>(v)) = sums.col(static_cast<Eigen::Index>(v)) / counts[v];
  } else {
    centroids = raw;
    for (Eigen::Index i = 0; i < n; ++i) voxel_of[static_cast<std::size_t>(i)] = i;
  }

  // statistical outlier removal on the centroids
  std::vector<char> keep(static_cast<std::size_t>(centroids.cols()), 1);
  if (options.outlier_neighbours > 0 && centroids.cols() > options.outlier_neighbours) {
    const double cell_m = options.voxel_m > 0 ? 2.5 * options.voxel_m : 0.0;
    keep = statisticalInliers(centroids, options.outlier_neighbours, options.outlier_stddev, cell_m);
  }

  Eigen::Index kept_centroids = 0;
  for (char k : keep) kept_centroids += k;
  cloud->fit_points.resize(3, kept_centroids);
  for (Eigen::Index v = 0, j = 0; v < centroids.cols(); ++v)
    if (keep[static_cast<std::size_t>(v)]) cloud->fit_points.col(j++) = centroids.col(v);
  Eigen::Index kept_raw = 0;
  for (Eigen::Index i = 0; i < n; ++i) kept_raw += keep[static_cast<std::size_t>(voxel_of[static_cast<std::size_t>(i)])];
  Eigen::Matrix3Xd inliers(3, kept_raw);
  for (Eigen::Index i = 0, j = 0; i < n; ++i)
    if (keep[static_cast<std::size_t>(voxel_of[static_cast<std::size_t>(i)])]) inliers.col(j++) = raw.col(i);
  cloud->points_base = std::move(inliers);
}

Result<constraints::Plane> detectPlane(const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                                       const Eigen::Vector3d& viewpoint_base, const PipelineOptions& options,
                                       std::size_t* inliers) {
  const Diagnostic none{"", 0, 0, "table", ""};
  if (points.cols() < 100) {
    Diagnostic d = none;
    d.message = "only " + std::to_string(points.cols()) + " background points";
    return Diagnostics{d};
  }
  // RANSAC on an even subsample of at most kRansacSample points (the background comes in raster
  // order, so a stride spreads it over every view and the whole image), with the adaptive
  // iteration count of PCL's RANSAC (99% confidence, at most 500 iterations) and a fixed seed.
  // Scoring 500 hypotheses against all ~250k background points was the whole cost of this stage;
  // the plane found on the sample is then refined on the full set, as PCL's
  // setOptimizeCoefficients did: inliers of the full set -> least squares -> the full set's
  // inliers of the refitted plane -> least squares again (in double precision). Those last
  // inliers are the reported ones, the same definition as before (within the threshold of the
  // refined plane).
  constexpr Eigen::Index kRansacSample = 20000;
  const Eigen::Index n = points.cols();
  const Eigen::Index step = std::max<Eigen::Index>(1, (n + kRansacSample - 1) / kRansacSample);
  const Eigen::Index m = (n + step - 1) / step;
  Eigen::Matrix3Xd sample(3, m);
  for (Eigen::Index j = 0; j < m; ++j) sample.col(j) = points.col(j * step);
  const double threshold = options.plane_threshold_m;
  std::mt19937 rng(20240611);
  std::uniform_int_distribution<Eigen::Index> pick(0, m - 1);
  Eigen::Vector3d best_normal = Eigen::Vector3d::Zero();
  double best_offset = 0.0;
  Eigen::Index best_count = 0;
  double needed = 500.0;
  for (int it = 0; it < 500 && it < needed; ++it) {
    const Eigen::Vector3d a = sample.col(pick(rng)), b = sample.col(pick(rng)), c = sample.col(pick(rng));
    const Eigen::Vector3d cross = (b - a).cross(c - a);
    const double norm = cross.norm();
    if (!(norm > 1e-12)) continue;  // a repeated or collinear triple: no plane
    const Eigen::Vector3d normal = cross / norm;
    const double offset = normal.dot(a);
    Eigen::Index count = 0;
    for (Eigen::Index j = 0; j < m; ++j) count += std::abs(normal.dot(sample.col(j)) - offset) <= threshold;
    if (count > best_count) {
      best_count = count;
      best_normal = normal;
      best_offset = offset;
      const double w = static_cast<double>(count) / static_cast<double>(m);
      const double p_none = 1.0 - w * w * w;
      needed = p_none <= 0.0 ? 0.0 : p_none >= 1.0 ? 500.0 : std::log(0.01) / std::log(p_none);
    }
  }
  // full-set inliers of a plane, and their least-squares plane (mean, covariance eigenvector)
  std::vector<Eigen::Index> inlier_indices;
  inlier_indices.reserve(static_cast<std::size_t>(n));
  const auto select = [&](const Eigen::Vector3d& normal, double offset) {
    inlier_indices.clear();
    for (Eigen::Index i = 0; i < n; ++i)
      if (std::abs(normal.dot(points.col(i)) - offset) <= threshold) inlier_indices.push_back(i);
  };
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  const auto refit = [&]() {
    mean.setZero();
    for (Eigen::Index i : inlier_indices) mean += points.col(i);
    mean /= static_cast<double>(inlier_indices.size());
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (Eigen::Index i : inlier_indices) {
      const Eigen::Vector3d d = points.col(i) - mean;
      cov.noalias() += d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    return Eigen::Vector3d(eig.eigenvectors().col(0).normalized());
  };
  // a plane must carry a real share of the background, not three collinear specks
  const std::size_t min_inliers = std::max<std::size_t>(100, static_cast<std::size_t>(n) / 20);
  if (best_count > 0) select(best_normal, best_offset);
  if (best_count > 0 && inlier_indices.size() >= 3) {
    const Eigen::Vector3d refined = refit();
    select(refined, refined.dot(mean));
  }
  if (best_count == 0 || inlier_indices.size() < min_inliers) {
    Diagnostic d = none;
    d.message = "RANSAC found " + std::to_string(best_count == 0 ? 0 : inlier_indices.size()) + " inliers of " +
                std::to_string(n) + " background points";
    return Diagnostics{d};
  }
  Eigen::Vector3d normal = refit();
  // the robot and the cameras are on the free side of the table
  if (normal.dot(viewpoint_base - mean) < 0) normal = -normal;
  constraints::Plane plane;
  plane.name = "table";
  plane.normal = normal;
  plane.offset_m = normal.dot(mean);
  if (inliers) *inliers = inlier_indices.size();
  return plane;
}

}  // namespace tangent::perception
