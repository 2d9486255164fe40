// The cleaning and plane stages of the pipeline: voxel grid, statistical outlier removal,
// RANSAC table plane. These are our own implementations of PCL's definitions (pcl::VoxelGrid,
// pcl::StatisticalOutlierRemoval, pcl::SACSegmentation with a plane model; see each function),
// not PCL: the library does not link PCL. PCL is their test reference
// (tests/perception/cloud_filters_test.cpp) and benchmark baseline
// (tests/benchmarks/slow_input_benchmark.cpp).

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include "detail/radix_sort.hpp"
#include "tangent/perception/pipeline.hpp"

namespace tangent::perception {
namespace {

using internal::bitWidth;
using internal::lowBits;
using internal::radixSortByKey;
using internal::shiftLeft;
using internal::shiftRight;

using Cell = std::array<std::int64_t, 3>;

// std::array's == is a memcmp call; these keys are compared for every point
bool sameCell(const Cell& a, const Cell& b) { return a[0] == b[0] && a[1] == b[1] && a[2] == b[2]; }


// Exact k nearest neighbours with a k-d tree: median splits along the widest extent of each
// node's points, leaves of up to kLeaf points, stored in tree order. A query starts in its own
// leaf and visits another subtree only when the subtree's lower bound on the distance (the
// per-axis offsets of the cuts on the way, Arya and Mount's incremental distance) is below the
// k-th distance found so far. The cost of a query does not depend on how far its neighbours are:
// the grid below, alone, walked shells of empty 1 cm cells out to an isolated point's
// neighbours, which took seconds on a cloud spread over metres (issue #10). It serves sparse
// clouds whole, and the grid's queries that end without k neighbours within one cell.
class KdTree {
 public:
  explicit KdTree(const Eigen::Matrix3Xd& points) {
    const std::size_t n = static_cast<std::size_t>(points.cols());
    std::vector<Entry> entries(n);
    for (std::size_t i = 0; i < n; ++i) {
      const auto c = points.col(static_cast<Eigen::Index>(i));
      entries[i] = Entry{{c.x(), c.y(), c.z()}, static_cast<std::uint32_t>(i)};
    }
    nodes_.reserve(2 * (n / kLeaf + 1));
    if (n > 0) build(&entries, 0, n);
    xyz_.resize(3 * n);
    ids_.resize(n);
    positions_.resize(n);
    for (std::size_t j = 0; j < n; ++j) {
      for (int a = 0; a < 3; ++a) xyz_[3 * j + static_cast<std::size_t>(a)] = entries[j].p[a];
      ids_[j] = entries[j].id;
      positions_[entries[j].id] = static_cast<std::uint32_t>(j);
    }
  }

  // The sum of the square roots of the k smallest squared distances from input point i (itself
  // included); *heap holds k values, scratch.
  double sumOfNearest(std::size_t i, std::vector<double>* heap) const {
    std::fill(heap->begin(), heap->end(), std::numeric_limits<double>::infinity());
    double offsets[3] = {0.0, 0.0, 0.0};
    search(0, point(positions_[i]), 0.0, offsets, heap);
    double sum = 0.0;
    for (const double d : *heap) sum += std::sqrt(d);
    return sum;
  }

  // For every point, the sum of the square roots of the k smallest squared distances from it
  // (itself included: distance 0), into (*sums)[point], in no particular order of the terms.
  // Queries go leaf by leaf, and each starts in its own leaf: its points, then up the ancestors,
  // the other child of each where it is nearer than the k-th distance so far (q lies in the
  // ancestor's region, so only the ancestor's cut separates q from that child).
  void sumsOfNearest(std::size_t k, std::vector<double>* sums) const {
    sums->assign(ids_.size(), 0.0);
    std::vector<double> heap(k);
    for (std::uint32_t leaf = 0; leaf < nodes_.size(); ++leaf) {
      if (nodes_[leaf].axis >= 0) continue;
      for (std::uint32_t j = nodes_[leaf].begin; j < nodes_[leaf].end; ++j) {
        std::fill(heap.begin(), heap.end(), std::numeric_limits<double>::infinity());
        const Eigen::Map<const Eigen::Vector3d> q = point(j);
        double offsets[3] = {0.0, 0.0, 0.0};
        search(leaf, q, 0.0, offsets, &heap);
        for (std::uint32_t child = leaf; child != 0;) {
          const std::uint32_t parent = nodes_[child].parent;
          const Node& node = nodes_[parent];
          const bool from_left = node.left == child;
          const double gap = std::max(0.0, from_left ? node.right_min - q[node.axis] : q[node.axis] - node.left_max);
          if (gap * gap * (1 - 1e-12) < heap.front()) {
            offsets[0] = offsets[1] = offsets[2] = 0.0;
            offsets[node.axis] = gap * gap;
            search(from_left ? node.right : node.left, q, gap * gap, offsets, &heap);
          }
          child = parent;
        }
        double sum = 0.0;
        for (const double d : heap) sum += std::sqrt(d);
        (*sums)[ids_[j]] = sum;
      }
    }
  }

 private:
  static constexpr std::size_t kLeaf = 12;

  Eigen::Map<const Eigen::Vector3d> point(std::size_t j) const { return Eigen::Map<const Eigen::Vector3d>(&xyz_[3 * j]); }

  struct Entry {
    double p[3];
    std::uint32_t id;
  };
  struct Node {
    int axis = -1;  // -1: a leaf of points [begin, end) in tree order
    // along the axis, the left child's points are at most left_max, the right child's at least
    // right_min (left_max <= right_min)
    double left_max = 0.0, right_min = 0.0;
    std::uint32_t left = 0, right = 0, parent = 0;
    std::uint32_t begin = 0, end = 0;
  };

  // node of entries [begin, end); returns its index
  std::uint32_t build(std::vector<Entry>* entries, std::size_t begin, std::size_t end) {
    const auto index = static_cast<std::uint32_t>(nodes_.size());
    nodes_.emplace_back();
    if (end - begin <= kLeaf) {
      nodes_[index].begin = static_cast<std::uint32_t>(begin);
      nodes_[index].end = static_cast<std::uint32_t>(end);
      return index;
    }
    double lo[3], hi[3];
    for (int a = 0; a < 3; ++a) lo[a] = hi[a] = (*entries)[begin].p[a];
    for (std::size_t i = begin + 1; i < end; ++i)
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], (*entries)[i].p[a]);
        hi[a] = std::max(hi[a], (*entries)[i].p[a]);
      }
    int axis = 0;
    for (int a = 1; a < 3; ++a)
      if (hi[a] - lo[a] > hi[axis] - lo[axis]) axis = a;
    // left: coordinates <= split, right: >= split (ties may go either way)
    const std::size_t mid = begin + (end - begin) / 2;
    std::nth_element(entries->begin() + static_cast<std::ptrdiff_t>(begin),
                     entries->begin() + static_cast<std::ptrdiff_t>(mid),
                     entries->begin() + static_cast<std::ptrdiff_t>(end),
                     [axis](const Entry& a, const Entry& b) { return a.p[axis] < b.p[axis]; });
    const double right_min = (*entries)[mid].p[axis];
    double left_max = (*entries)[begin].p[axis];
    for (std::size_t i = begin + 1; i < mid; ++i) left_max = std::max(left_max, (*entries)[i].p[axis]);
    const std::uint32_t left = build(entries, begin, mid);
    const std::uint32_t right = build(entries, mid, end);
    nodes_[left].parent = nodes_[right].parent = index;
    Node& node = nodes_[index];
    node.axis = axis;
    node.left_max = left_max;
    node.right_min = right_min;
    node.left = left;
    node.right = right;
    return index;
  }

  // *heap: a max-heap of the k smallest squared distances so far (+inf: none yet). `bound` is
  // the squared distance from q to the node's region as the cuts above bound it: the sum of the
  // squared per-axis offsets[].
  void search(std::uint32_t index, const Eigen::Map<const Eigen::Vector3d>& q, double bound, double* offsets,
              std::vector<double>* heap) const {
    const Node& node = nodes_[index];
    if (node.axis < 0) {
      double* h = heap->data();
      const std::size_t k = heap->size();
      double worst = h[0];
      for (std::uint32_t j = node.begin; j < node.end; ++j) {
        const double d = (point(j) - q).squaredNorm();
        if (d < worst) worst = replaceTop(h, k, d);
      }
      return;
    }
    // the nearer child first; the other lies at least `gap` away along the axis
    const double to_left = q[node.axis] - node.left_max, to_right = node.right_min - q[node.axis];
    const bool left_first = to_left < to_right;
    search(left_first ? node.left : node.right, q, bound, offsets, heap);
    const double gap = std::max(0.0, left_first ? to_right : to_left);
    const double cut = gap * gap;
    // A region no nearer than the k-th distance cannot change the k smallest distances (a point
    // there at most ties). The bound is shrunk by a relative 1e-12 so that its rounding (it is
    // summed differently from a point's distance) cannot skip a point that is nearer by an ulp;
    // and the comparison is strict, so that duplicates (all at distance 0) end the search.
    const double far_bound = bound - offsets[node.axis] + cut;
    if (far_bound * (1 - 1e-12) < heap->front()) {
      const double saved = offsets[node.axis];
      offsets[node.axis] = cut;
      search(left_first ? node.right : node.left, q, far_bound, offsets, heap);
      offsets[node.axis] = saved;
    }
  }

  // the largest entry of the max-heap h[0, n) replaced by d, sifted down; returns the new largest
  static double replaceTop(double* h, std::size_t n, double d) {
    std::size_t i = 0;
    for (;;) {
      const std::size_t l = 2 * i + 1;
      if (l >= n) break;
      const std::size_t c = l + 1 < n && h[l + 1] > h[l] ? l + 1 : l;
      if (!(h[c] > d)) break;
      h[i] = h[c];
      i = c;
    }
    h[i] = d;
    return h[0];
  }

  std::vector<Node> nodes_;
  std::vector<double> xyz_;          // the points in tree order
  std::vector<std::uint32_t> ids_;   // their columns in the input
  std::vector<std::uint32_t> positions_;  // and back: each input column's place in tree order
};

// Exact k nearest neighbours of dense clouds on a uniform grid of cells of `cell_m`: every point
// within one cell width of a query lies in the 27 cells around the query's cell, so when k of
// them are that close they are its k nearest. Voxel centroids on a surface are several per cell of
// 2.5 voxels, so nearly every query ends there, and the 27 cells around a cell are looked up once
// for all its points. A query with fewer than k points that close looks in the 125 cells around
// its cell, which hold every point within two cell widths (the rim of a surface); one with fewer
// than k even there (a sparse part of the cloud, an isolated point) is answered by `fallback`
// (the k-d tree): walking shells of cells further out, as this grid once did, visited every
// empty cell out to an isolated point's neighbours.
// The points are sorted by cell (a stable radix sort of the packed cell coordinates).
class GridKnn {
 public:
  GridKnn(const Eigen::Matrix3Xd& points, double cell_m) : cell_m_(cell_m) {
    const std::size_t n = static_cast<std::size_t>(points.cols());
    const auto cellOf = [&](std::size_t i) {
      const Eigen::Vector3d c = (points.col(static_cast<Eigen::Index>(i)) / cell_m).array().floor();
      return Cell{static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()), static_cast<std::int64_t>(c.z())};
    };
    if (n == 0) return;
    lo_ = cellOf(0);
    Cell hi = lo_;
    for (std::size_t i = 1; i < n; ++i) {
      const Cell c = cellOf(i);
      for (std::size_t a = 0; a < 3; ++a) {
        lo_[a] = std::min(lo_[a], c[a]);
        hi[a] = std::max(hi[a], c[a]);
      }
    }
    for (std::size_t a = 0; a < 3; ++a) {
      span_[a] = static_cast<std::uint64_t>(hi[a]) - static_cast<std::uint64_t>(lo_[a]);
      bits_[a] = bitWidth(span_[a]);
    }
    if (bits_[0] + bits_[1] + bits_[2] > 64) return;  // not ok(): a cloud of thousands of kilometres
    std::vector<std::uint64_t> keys(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Cell c = cellOf(i);
      keys[i] = pack(static_cast<std::uint64_t>(c[0]) - static_cast<std::uint64_t>(lo_[0]),
                     static_cast<std::uint64_t>(c[1]) - static_cast<std::uint64_t>(lo_[1]),
                     static_cast<std::uint64_t>(c[2]) - static_cast<std::uint64_t>(lo_[2]));
    }
    order_.resize(n);
    for (std::size_t i = 0; i < n; ++i) order_[i] = static_cast<std::uint32_t>(i);
    radixSortByKey(&keys, &order_, bits_[0] + bits_[1] + bits_[2]);
    sorted_.resize(3, static_cast<Eigen::Index>(n));
    for (std::size_t j = 0; j < n; ++j) sorted_.col(static_cast<Eigen::Index>(j)) = points.col(order_[j]);
    for (std::size_t j = 0; j < n;) {
      std::size_t end = j;
      while (end < n && keys[end] == keys[j]) ++end;
      runs_.push_back(Run{keys[j], static_cast<std::uint32_t>(j), static_cast<std::uint32_t>(end - j)});
      j = end;
    }
    // the table: one slot per occupied cell, at most half full
    capacity_ = 16;
    while (capacity_ < 2 * runs_.size()) capacity_ *= 2;
    table_.assign(capacity_, kEmpty);
    for (std::uint32_t r = 0; r < runs_.size(); ++r) {
      std::size_t slot = hash(runs_[r].key);
      while (table_[slot] != kEmpty) slot = (slot + 1) & (capacity_ - 1);
      table_[slot] = r;
    }
    ok_ = true;
  }

  // false when the cells' coordinates do not fit in 64 bits
  bool ok() const { return ok_; }
  double pointsPerCell() const { return runs_.empty() ? 0.0 : static_cast<double>(order_.size()) / static_cast<double>(runs_.size()); }

  // For every point, the sum of the square roots of the k smallest squared distances from it
  // (itself included), into (*sums)[point]; fallback(i) gives it for input point i when fewer
  // than k points are within two cell widths.
  // Per cell, the points of the 27 cells around it are copied once into one array per
  // coordinate, so that the distances of each query are a loop the compiler vectorises. A query
  // with fewer than k of them within one cell width looks at the 125 cells around its cell
  // (every point within two cell widths lies in them) before the fallback: points at the rim of
  // a surface have their k nearest just beyond one cell width, and building the k-d tree for
  // the whole cloud because of them was a fifth of the cleaning.
  template <typename Fallback>
  void sumsOfNearest(std::size_t k, const Fallback& fallback, std::vector<double>* sums) const {
    sums->assign(order_.size(), 0.0);
    Block inner, outer;
    std::vector<double> distances, near;
    const double within = cell_m_ * cell_m_, within2 = 4 * within;
    for (const Run& run : runs_) {
      const std::uint64_t c[3] = {shiftRight(run.key, bits_[1] + bits_[2]), shiftRight(run.key, bits_[2]) & lowBits(bits_[1]),
                                  run.key & lowBits(bits_[2])};
      gather(c, 1, &inner);
      bool outer_gathered = false;
      // the k-th distance of the cell's previous query: its neighbours' is close to it
      double guess = std::numeric_limits<double>::infinity();
      for (std::uint32_t j = run.begin; j < run.begin + run.count; ++j) {
        const double qx = sorted_(0, j), qy = sorted_(1, j), qz = sorted_(2, j);
        std::size_t kept = nearWithin(inner, qx, qy, qz, within, &distances, &near);
        if (kept < k) {
          if (!outer_gathered) gather(c, 2, &outer), outer_gathered = true;
          kept = nearWithin(outer, qx, qy, qz, within2, &distances, &near);
        }
        double sum = 0.0;
        if (kept >= k) {
          sum = sumOfSmallest(near.data(), kept, k, guess, distances.data(), &guess);
        } else {
          sum = fallback(order_[j]);
        }
        (*sums)[order_[j]] = sum;
      }
    }
  }

 private:
  struct Run {
    std::uint64_t key;             // the cell, packed
    std::uint32_t begin, count;    // its points in cell order
  };
  // the points of the cells around one cell, one array per coordinate
  struct Block {
    std::vector<double> x, y, z;
  };

  // the points of the (2 ring + 1)^3 cells around cell c into *out
  void gather(const std::uint64_t c[3], int ring, Block* out) const {
    out->x.clear(), out->y.clear(), out->z.clear();
    for (int dx = -ring; dx <= ring; ++dx)
      for (int dy = -ring; dy <= ring; ++dy)
        for (int dz = -ring; dz <= ring; ++dz) {
          const int d[3] = {dx, dy, dz};
          std::uint64_t at[3];
          bool inside = true;
          for (int a = 0; a < 3; ++a) {
            at[a] = c[a] + static_cast<std::uint64_t>(static_cast<std::int64_t>(d[a]));
            inside = inside && !(d[a] < 0 && c[a] < static_cast<std::uint64_t>(-d[a])) && at[a] <= span_[a];
          }
          if (!inside) continue;
          if (const Run* other = find(pack(at[0], at[1], at[2])))
            for (std::uint32_t m = other->begin; m < other->begin + other->count; ++m) {
              out->x.push_back(sorted_(0, m));
              out->y.push_back(sorted_(1, m));
              out->z.push_back(sorted_(2, m));
            }
        }
  }

  // The sum of the square roots of the k smallest of a[0, n) (k <= n), and the k-th smallest into
  // *kth. The values are split at `guess` without branches (those at most it stay in a, the
  // others go to scratch, which holds n), and only the side that holds the k-th is partially
  // sorted: with a guess near the k-th, a few values instead of all n, whose comparisons in
  // std::nth_element were the outlier removal's mispredicted branches.
  // the m-th smallest of a[0, n) to a[m], the smaller before it (std::nth_element's contract);
  // a few values are sorted by insertion instead, without nth_element's set-up
  static void select(double* a, std::size_t n, std::size_t m) {
    if (n > 12) {
      std::nth_element(a, a + m, a + n);
      return;
    }
    for (std::size_t i = 1; i < n; ++i) {
      const double v = a[i];
      std::size_t j = i;
      for (; j > 0 && a[j - 1] > v; --j) a[j] = a[j - 1];
      a[j] = v;
    }
  }

  static double sumOfSmallest(double* a, std::size_t n, std::size_t k, double guess, double* scratch, double* kth) {
    std::size_t low = 0, high = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const double d = a[i];
      const bool at_most = d <= guess;
      a[low] = d;  // low <= i: a[i] was read
      scratch[high] = d;
      low += at_most ? 1u : 0u;
      high += at_most ? 0u : 1u;
    }
    double sum = 0.0;
    if (low >= k) {
      select(a, low, k - 1);
      for (std::size_t m = 0; m < k; ++m) sum += std::sqrt(a[m]);
      *kth = a[k - 1];
    } else {
      const std::size_t rest = k - low;
      select(scratch, high, rest - 1);
      for (std::size_t m = 0; m < low; ++m) sum += std::sqrt(a[m]);
      for (std::size_t m = 0; m < rest; ++m) sum += std::sqrt(scratch[m]);
      *kth = scratch[rest - 1];
    }
    return sum;
  }

  // the squared distances from q to the block's points that are at most `limit`, into
  // near[0, returned count): every distance is computed (a loop without branches), then
  // compacted
  static std::size_t nearWithin(const Block& b, double qx, double qy, double qz, double limit,
                                std::vector<double>* distances, std::vector<double>* near) {
    const std::size_t n = b.x.size();
    if (distances->size() < n) distances->resize(n), near->resize(n);
    double* d = distances->data();
    const double *x = b.x.data(), *y = b.y.data(), *z = b.z.data();
    for (std::size_t m = 0; m < n; ++m) {
      const double ex = x[m] - qx, ey = y[m] - qy, ez = z[m] - qz;
      d[m] = ex * ex + ey * ey + ez * ez;
    }
    double* out = near->data();
    std::size_t kept = 0;
    for (std::size_t m = 0; m < n; ++m) {
      out[kept] = d[m];
      kept += d[m] <= limit ? 1u : 0u;
    }
    return kept;
  }

  static constexpr std::uint32_t kEmpty = 0xffffffffu;

  std::uint64_t pack(std::uint64_t x, std::uint64_t y, std::uint64_t z) const {
    return shiftLeft(shiftLeft(x, bits_[1]) | y, bits_[2]) | z;
  }
  std::size_t hash(std::uint64_t key) const {
    return static_cast<std::size_t>((key * 0x9E3779B97F4A7C15ull) >> 32) & (capacity_ - 1);
  }
  const Run* find(std::uint64_t key) const {
    for (std::size_t slot = hash(key);; slot = (slot + 1) & (capacity_ - 1)) {
      const std::uint32_t r = table_[slot];
      if (r == kEmpty) return nullptr;
      if (runs_[r].key == key) return &runs_[r];
    }
  }

  double cell_m_;
  bool ok_ = false;
  Cell lo_{0, 0, 0};
  std::uint64_t span_[3] = {0, 0, 0};
  int bits_[3] = {0, 0, 0};
  std::vector<std::uint32_t> order_;  // input columns in cell order
  Eigen::Matrix3Xd sorted_;           // the points in cell order
  std::vector<Run> runs_;             // the occupied cells, in key order
  std::vector<std::uint32_t> table_;  // open addressing: run numbers
  std::size_t capacity_ = 0;
};

// the grid serves clouds with at least this many points per occupied cell on average (the
// bundled scenes' objects: 5.6 to 7, of which 97 % end in the grid); sparser ones, whose queries
// mostly would not, use the k-d tree alone
constexpr double kDenseCell = 4.0;

// Statistical outlier removal with PCL's definition (pcl::StatisticalOutlierRemoval, which this
// implements without PCL): a point's score is the mean distance to its k nearest neighbours, itself excluded;
// points scoring above mean + stddev_mul * (sample standard deviation) of all scores are outliers.
// Scores are kept in float as PCL does; distances come from double coordinates (PCL's were float),
// which can only move a point whose score ties the threshold to the last bit.
std::vector<char> statisticalInliers(const Eigen::Matrix3Xd& points, int k, double stddev_mul, double cell_m) {
  const Eigen::Index n = points.cols();
  // the k + 1 nearest include the point itself at distance 0: their sum is PCL's sum over the
  // k neighbours (PCL adds in ascending order; this differs only in rounding)
  const std::size_t k1 = static_cast<std::size_t>(k) + 1;
  std::vector<double> sums;
  // a grid of cells of 2.5 voxels for a cloud dense enough that most queries end in its first
  // shell (the centroids of a surface: several per cell), else the tree alone
  std::optional<GridKnn> grid;
  if (cell_m > 0) grid.emplace(points, cell_m);
  if (grid && grid->ok() && grid->pointsPerCell() >= kDenseCell) {
    std::optional<KdTree> tree;  // built when a first query needs it
    std::vector<double> heap(k1);
    grid->sumsOfNearest(
        k1,
        [&](std::size_t i) {
          if (!tree) tree.emplace(points);
          return tree->sumOfNearest(i, &heap);
        },
        &sums);
  } else {
    KdTree(points).sumsOfNearest(k1, &sums);
  }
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
  // not only the centroids). The points are sorted by voxel (a stable radix sort of the voxel
  // coordinates packed into one key, relative to the cloud's lowest voxel), so each voxel's
  // points are one run, in the order of the raw points, which is the order they are summed in.
  // (A hash map of voxels, which this replaced, missed the cache on every point of a sparse
  // cloud spread over metres: a table of a million voxels.) Points are numbered in 32 bits: a
  // cloud holds fewer than 4 billion.
  std::vector<std::uint32_t> voxel_of(static_cast<std::size_t>(n));
  Eigen::Matrix3Xd centroids;
  if (options.voxel_m > 0) {
    const auto cellOf = [&](Eigen::Index i) {
      const Eigen::Vector3d c = (raw.col(i) / options.voxel_m).array().floor();
      return Cell{static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()), static_cast<std::int64_t>(c.z())};
    };
    Cell lo = cellOf(0), hi = lo;
    for (Eigen::Index i = 1; i < n; ++i) {
      const Cell c = cellOf(i);
      for (std::size_t a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], c[a]);
        hi[a] = std::max(hi[a], c[a]);
      }
    }
    int bits[3];
    for (std::size_t a = 0; a < 3; ++a)
      bits[a] = bitWidth(static_cast<std::uint64_t>(hi[a]) - static_cast<std::uint64_t>(lo[a]));
    std::vector<std::uint32_t> order(static_cast<std::size_t>(n));
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
    std::size_t voxels = 0;
    if (bits[0] + bits[1] + bits[2] <= 64) {
      std::vector<std::uint64_t> keys(static_cast<std::size_t>(n));
      for (Eigen::Index i = 0; i < n; ++i) {
        const Cell c = cellOf(i);
        std::uint64_t key = static_cast<std::uint64_t>(c[0]) - static_cast<std::uint64_t>(lo[0]);
        key = shiftLeft(key, bits[1]) | (static_cast<std::uint64_t>(c[1]) - static_cast<std::uint64_t>(lo[1]));
        key = shiftLeft(key, bits[2]) | (static_cast<std::uint64_t>(c[2]) - static_cast<std::uint64_t>(lo[2]));
        keys[static_cast<std::size_t>(i)] = key;
      }
      radixSortByKey(&keys, &order, bits[0] + bits[1] + bits[2]);
      for (std::size_t j = 0; j < order.size(); ++j) {
        voxels += j > 0 && keys[j] != keys[j - 1] ? 1u : 0u;
        voxel_of[order[j]] = static_cast<std::uint32_t>(voxels);
      }
    } else {
      // a cloud spanning more than 2^64 voxels (thousands of kilometres at millimetres): the
      // voxel coordinates compared as they are
      std::vector<Cell> cells(static_cast<std::size_t>(n));
      for (Eigen::Index i = 0; i < n; ++i) cells[static_cast<std::size_t>(i)] = cellOf(i);
      std::stable_sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) { return cells[a] < cells[b]; });
      for (std::size_t j = 0; j < order.size(); ++j) {
        voxels += j > 0 && !sameCell(cells[order[j]], cells[order[j - 1]]) ? 1u : 0u;
        voxel_of[order[j]] = static_cast<std::uint32_t>(voxels);
      }
    }
    ++voxels;
    // sums in the order of the raw points
    Eigen::Matrix3Xd sums = Eigen::Matrix3Xd::Zero(3, static_cast<Eigen::Index>(voxels));
    std::vector<int> counts(voxels, 0);
    for (Eigen::Index i = 0; i < n; ++i) {
      const std::uint32_t v = voxel_of[static_cast<std::size_t>(i)];
      sums.col(v) += raw.col(i);
      ++counts[v];
    }
    centroids.resize(3, static_cast<Eigen::Index>(voxels));
    for (std::size_t v = 0; v < voxels; ++v)
      centroids.col(static_cast<Eigen::Index>(v)) = sums.col(static_cast<Eigen::Index>(v)) / counts[v];
  } else {
    centroids = raw;
    for (Eigen::Index i = 0; i < n; ++i) voxel_of[static_cast<std::size_t>(i)] = static_cast<std::uint32_t>(i);
  }

  // statistical outlier removal on the centroids
  std::vector<char> keep(static_cast<std::size_t>(centroids.cols()), 1);
  if (options.outlier_neighbours > 0 && centroids.cols() > options.outlier_neighbours) {
    keep = statisticalInliers(centroids, options.outlier_neighbours, options.outlier_stddev,
                              options.voxel_m > 0 ? 2.5 * options.voxel_m : 0.0);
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
