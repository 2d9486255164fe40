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

// Exact k nearest neighbours on a uniform grid of cells of `cell_m`: the query's cell, then
// shells of cells around it, until the k-th distance found is within the shell radius (every
// unvisited point is at least radius away). The centroids of a voxel grid are about one per voxel,
// so with cells of 2.5 voxels nearly every query ends after the first shell (27 cells); PCL's
// k-d tree (one build per object plus a tree descent per query) cost most of the cleaning stage.
class GridKnn {
 public:
  GridKnn(const Eigen::Matrix3Xd& points, double cell_m) : points_(points), cell_m_(cell_m) {
    const Eigen::Index n = points.cols();
    cells_.resize(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) cells_[static_cast<std::size_t>(i)] = cellOf(points.col(i));
    // points grouped by cell: sorted by cell, then one hash entry per occupied cell
    order_.resize(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) order_[static_cast<std::size_t>(i)] = i;
    std::sort(order_.begin(), order_.end(), [&](Eigen::Index a, Eigen::Index b) {
      return cells_[static_cast<std::size_t>(a)] < cells_[static_cast<std::size_t>(b)];
    });
    capacity_ = 16;
    while (capacity_ < 2 * static_cast<std::size_t>(n)) capacity_ *= 2;
    table_.assign(capacity_, Range{});
    for (std::size_t k = 0; k < order_.size();) {
      const Cell& c = cells_[static_cast<std::size_t>(order_[k])];
      std::size_t end = k;
      while (end < order_.size() && cells_[static_cast<std::size_t>(order_[end])] == c) ++end;
      std::size_t slot = hash(c);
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
    const Eigen::Vector3d q = points_.col(query);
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
              candidates->push_back((points_.col(order_[j]) - q).squaredNorm());
          }
      if (candidates->size() < k) continue;
      std::nth_element(candidates->begin(), candidates->begin() + static_cast<std::ptrdiff_t>(k - 1),
                       candidates->end());
      // every point not yet visited is at least r cells away
      const double radius = static_cast<double>(r) * cell_m_;
      if ((*candidates)[k - 1] <= radius * radius || r == reach) return;
    }
  }

 private:
  using Cell = std::array<std::int64_t, 3>;
  struct Range {
    Cell cell{0, 0, 0};
    std::size_t begin = 0, count = 0;  // count 0: an empty slot
  };

  Cell cellOf(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d c = (p / cell_m_).array().floor();
    return {static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()), static_cast<std::int64_t>(c.z())};
  }
  std::size_t hash(const Cell& c) const {
    std::uint64_t h = static_cast<std::uint64_t>(c[0]) * 0x9E3779B97F4A7C15ull ^
                      static_cast<std::uint64_t>(c[1]) * 0xC2B2AE3D27D4EB4Full ^
                      static_cast<std::uint64_t>(c[2]) * 0x165667B19E3779F9ull;
    h ^= h >> 29;
    return static_cast<std::size_t>(h) & (capacity_ - 1);
  }
  const Range* find(const Cell& c) const {
    for (std::size_t slot = hash(c);; slot = (slot + 1) & (capacity_ - 1)) {
      const Range& r = table_[slot];
      if (r.count == 0) return nullptr;
      if (r.cell == c) return &r;
    }
  }

  const Eigen::Matrix3Xd& points_;
  double cell_m_;
  std::vector<Cell> cells_;
  std::vector<Eigen::Index> order_;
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
  std::vector<float> scores(static_cast<std::size_t>(n));
  std::vector<double> nearest;
  double sum = 0.0, sq_sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    grid.search(i, static_cast<std::size_t>(k) + 1, &nearest);
    // the k + 1 nearest include the point itself at distance 0: their sum is PCL's sum over the
    // k neighbours (PCL adds in ascending order; this differs only in rounding)
    double dist_sum = 0.0;
    for (std::size_t j = 0; j <= static_cast<std::size_t>(k); ++j) dist_sum += std::sqrt(nearest[j]);
    const float score = static_cast<float>(dist_sum / k);
    scores[static_cast<std::size_t>(i)] = score;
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
    using Key = std::array<std::int64_t, 3>;
    std::vector<Key> keys(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d c = (raw.col(i) / options.voxel_m).array().floor();
      keys[static_cast<std::size_t>(i)] = {static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()),
                                           static_cast<std::int64_t>(c.z())};
    }
    // open addressing, at most half full; a slot holds its voxel's key and number (-1: empty)
    std::size_t capacity = 16;
    while (capacity < 2 * static_cast<std::size_t>(n)) capacity *= 2;
    struct Slot {
      Key key;
      std::int64_t voxel;
    };
    std::vector<Slot> table(capacity, Slot{Key{0, 0, 0}, -1});
    std::vector<Eigen::Index> first_points;  // one per voxel, in order of first appearance
    for (Eigen::Index i = 0; i < n; ++i) {
      const Key& k = keys[static_cast<std::size_t>(i)];
      std::uint64_t h = static_cast<std::uint64_t>(k[0]) * 0x9E3779B97F4A7C15ull ^
                        static_cast<std::uint64_t>(k[1]) * 0xC2B2AE3D27D4EB4Full ^
                        static_cast<std::uint64_t>(k[2]) * 0x165667B19E3779F9ull;
      h ^= h >> 29;
      std::size_t slot = static_cast<std::size_t>(h) & (capacity - 1);
      while (table[slot].voxel >= 0 && table[slot].key != k) slot = (slot + 1) & (capacity - 1);
      if (table[slot].voxel < 0) {
        table[slot] = Slot{k, static_cast<std::int64_t>(first_points.size())};
        first_points.push_back(i);
      }
      voxel_of[static_cast<std::size_t>(i)] = static_cast<Eigen::Index>(table[slot].voxel);
    }
    // voxels in lexicographic key order (deterministic, independent of the point order)
    const std::size_t voxels = first_points.size();
    std::vector<Eigen::Index> order(voxels);
    for (std::size_t v = 0; v < voxels; ++v) order[v] = static_cast<Eigen::Index>(v);
    std::sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) {
      return keys[static_cast<std::size_t>(first_points[static_cast<std::size_t>(a)])] <
             keys[static_cast<std::size_t>(first_points[static_cast<std::size_t>(b)])];
    });
    std::vector<Eigen::Index> rank(voxels);
    for (std::size_t r = 0; r < voxels; ++r) rank[static_cast<std::size_t>(order[r])] = static_cast<Eigen::Index>(r);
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
