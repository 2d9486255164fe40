#include "tangent/perception/pipeline.hpp"

#include "tangent/core/parallel_for.hpp"
#include "tangent/perception/multiview.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <sstream>
#include <system_error>
#include <thread>

namespace tangent::perception {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Pixels within `radius` of a change of id (including the background border) are unreliable:
// depth there mixes foreground and background, and SAM2 masks are a pixel or two off. Mark the
// id changes, then grow the marks by `radius` (one dilation for all ids at once).
// A pixel whose id differs from its right or lower neighbour marks itself and those two
// neighbours. Written as whole-image comparisons and ORs of shifted views, which OpenCV runs
// vectorised, instead of a branch per pixel and neighbour.
cv::Mat edgeBand(const InstanceMask& mask, int radius) {
  const int width = mask.width, height = mask.height;
  cv::Mat edges(height, width, CV_8U, cv::Scalar(0));
  if (width == 0 || height == 0) return edges;
  // a read-only view of the ids (equality does not care about their sign)
  const cv::Mat ids(height, width, CV_32S, const_cast<std::uint32_t*>(mask.ids.data()));
  cv::Mat change(height, width, CV_8U, cv::Scalar(0)), down;
  if (width > 1) {
    cv::Mat right = change.colRange(0, width - 1);
    cv::compare(ids.colRange(0, width - 1), ids.colRange(1, width), right, cv::CMP_NE);
  }
  if (height > 1) {
    cv::Mat upper = change.rowRange(0, height - 1);
    cv::compare(ids.rowRange(0, height - 1), ids.rowRange(1, height), down, cv::CMP_NE);
    cv::bitwise_or(upper, down, upper);
  }
  change.copyTo(edges);
  if (width > 1) {
    cv::Mat to = edges.colRange(1, width);
    cv::bitwise_or(to, change.colRange(0, width - 1), to);
  }
  if (height > 1) {
    cv::Mat to = edges.rowRange(1, height);
    cv::bitwise_or(to, change.rowRange(0, height - 1), to);
  }
  if (radius > 1) {
    const int k = 2 * (radius - 1) + 1;
    cv::dilate(edges, edges, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
  }
  return edges;
}

bool isFlying(const DepthImage& depth, int u, int v, float z, const PipelineOptions& o) {
  const double limit = o.discontinuity_abs_m + o.discontinuity_rel * z;
  const int du[4] = {1, -1, 0, 0};
  const int dv[4] = {0, 0, 1, -1};
  for (int i = 0; i < 4; ++i) {
    const int uu = u + du[i], vv = v + dv[i];
    if (uu < 0 || vv < 0 || uu >= depth.width || vv >= depth.height) continue;
    const float zn = depth.at(uu, vv);
    // a missing neighbour is not evidence of an edge; sensors drop pixels everywhere
    if (zn > 0 && std::abs(zn - z) > limit) return true;
  }
  return false;
}

// Median of the object's own valid depths in the (2r+1) x (2r+1) window around (u, v); the
// pixel's own depth when fewer than half of the window are valid (no support for a robust
// estimate). Of an even count, the upper of the two middle values.
// This runs for every surviving object pixel (~260k per scene), so it is incremental. Pixels come
// in raster order and the window slides along the row: one column leaves, one enters. Each column
// of the window is kept sorted (gathered once, when it enters), and the window remembers a
// current value m with, per column, how many of its values are below m and how many at most m.
// Sliding only updates those counts for the two columns; m is then walked to the value of the
// wanted rank, one distinct value at a time, by taking the smallest next (or largest previous)
// value over the columns. Neighbouring windows share all but two columns, so m moves by a few
// ranks: a few comparisons per column, where keeping the whole window sorted cost a pass over it
// per entering and leaving value. m is always a value of the window, the one of that rank, so
// the result is exactly the sorted window's middle value, not an approximation. A new row,
// another id or a jump of more than a window width starts the window afresh.
class WindowMedian {
 public:
  WindowMedian(const DepthImage& depth, const InstanceMask& mask, int r)
      : depth_(depth),
        mask_(mask),
        r_(r),
        side_(static_cast<std::size_t>(2 * r + 1)),
        window_(side_ * side_),
        stride_(side_ + 2),
        values_(side_ * stride_),
        columns_(side_) {}

  // (u, v) must hold a valid depth of a non-zero id: it seeds m on a fresh window
  float operator()(int u, int v) {
    const std::uint32_t id = mask_.at(u, v);
    if (v != v_ || id != id_ || u <= u_ || u - u_ > 2 * r_ + 1) {
      restart(u, v, id);
    } else {
      while (u_ < u) slide();
    }
    if (2 * n_ < window_) return depth_.at(u, v);
    settle();
    return m_;
  }

 private:
  // A column's sorted values sit at values_[slot * stride_ + 1 ...], between a -inf and a +inf
  // sentinel, so the walk in settle() reads its neighbours of m without bounds checks.
  struct Column {
    std::size_t size = 0;
    std::size_t below = 0;  // values < m_
    std::size_t upto = 0;   // values <= m_
  };

  float* valuesOf(std::size_t slot) { return values_.data() + slot * stride_ + 1; }

  // the window's columns are u - r .. u + r: x + r >= 0, and one slot per column
  std::size_t slotOf(int x) const { return static_cast<std::size_t>(x + r_) % side_; }

  // The valid depths of id_ in column x of rows v_ - r .. v_ + r, sorted, into x's slot, with
  // their counts against m_. The column is sorted by a fixed network (odd-even transposition,
  // other values as +inf so they sort last): noisy depths made the branches of an insertion
  // sort mispredict.
  void gather(int x) {
    const std::size_t slot = slotOf(x);
    float* out = valuesOf(slot);
    Column& c = columns_[slot];
    std::size_t count = 0;
    if (x >= 0 && x < depth_.width) {
      const std::size_t width = static_cast<std::size_t>(depth_.width);
      const float* z_col = depth_.depth_m.data() + static_cast<std::size_t>(x);
      const std::uint32_t* id_col = mask_.ids.data() + static_cast<std::size_t>(x);
      const int y0 = v_ - r_;
      for (std::size_t k = 0; k < side_; ++k) {
        const int y = y0 + static_cast<int>(k);
        const bool inside = y >= 0 && y < depth_.height;
        const float z = inside ? z_col[static_cast<std::size_t>(y) * width] : 0.0f;
        const bool valid = z > 0 && inside && id_col[static_cast<std::size_t>(y) * width] == id_;
        out[k] = valid ? z : std::numeric_limits<float>::infinity();
        count += valid ? 1u : 0u;
      }
      const auto exchange = [out](std::size_t i, std::size_t j) {
        const float a = out[i], b = out[j];
        out[i] = std::min(a, b);
        out[j] = std::max(a, b);
      };
      if (side_ == 7) {
        // the default window (depth_median_px 3): a 16-comparator network (Knuth, TAOCP 5.3.4)
        // instead of the transposition sort's 21 (Pipeline.InMaskMedianMatchesABruteForceMedian)
        static constexpr std::uint8_t kNetwork[16][2] = {{0, 6}, {2, 3}, {4, 5}, {0, 2}, {1, 4}, {3, 6},
                                                         {0, 1}, {2, 5}, {3, 4}, {1, 2}, {4, 6}, {2, 3},
                                                         {4, 5}, {1, 2}, {3, 4}, {5, 6}};
        for (const auto& pair : kNetwork) exchange(pair[0], pair[1]);
      } else {
        for (std::size_t pass = 0; pass < side_; ++pass)
          for (std::size_t j = pass & 1; j + 1 < side_; j += 2) exchange(j, j + 1);
      }
    }
    out[-1] = -std::numeric_limits<float>::infinity();
    out[count] = std::numeric_limits<float>::infinity();
    c.size = count;
    c.below = c.upto = 0;
    for (std::size_t k = 0; k < count; ++k) {
      c.below += out[k] < m_ ? 1u : 0u;
      c.upto += out[k] <= m_ ? 1u : 0u;
    }
    n_ += c.size;
    below_ += c.below;
    upto_ += c.upto;
  }

  void restart(int u, int v, std::uint32_t id) {
    u_ = u;
    v_ = v;
    id_ = id;
    m_ = depth_.at(u, v);
    n_ = below_ = upto_ = 0;
    for (int x = u - r_; x <= u + r_; ++x) gather(x);
  }

  // the window moves one pixel right: column u - r leaves, u + r + 1 enters (the same slot)
  void slide() {
    const Column& leaving = columns_[slotOf(u_ - r_)];
    n_ -= leaving.size;
    below_ -= leaving.below;
    upto_ -= leaving.upto;
    gather(u_ + r_ + 1);
    ++u_;
  }

  // Walk m_ to the value of rank n_ / 2: while fewer than rank + 1 values are <= m_, the next
  // distinct value above m_ is the smallest of the columns' first values above it; while more
  // than rank values are below m_, the largest of their last values below it. A column's counts
  // against the new m_ are then its old counts on one side and a count over its (at most 2r+1)
  // values on the other: a fixed loop, where stepping over runs of equal values (quantised depths)
  // was a branch that mispredicted.
  void settle() {
    const std::size_t rank = n_ / 2;
    while (upto_ <= rank) {
      float next = std::numeric_limits<float>::infinity();
      for (std::size_t s = 0; s < side_; ++s) next = std::min(next, valuesOf(s)[columns_[s].upto]);
      m_ = next;
      below_ = upto_ = 0;
      for (std::size_t s = 0; s < side_; ++s) {
        Column& c = columns_[s];
        const float* a = valuesOf(s);
        c.below = c.upto;
        c.upto = 0;
        for (std::size_t k = 0; k < c.size; ++k) c.upto += a[k] <= m_ ? 1u : 0u;
        below_ += c.below;
        upto_ += c.upto;
      }
    }
    while (below_ > rank) {
      float previous = -std::numeric_limits<float>::infinity();
      for (std::size_t s = 0; s < side_; ++s)
        previous = std::max(previous, valuesOf(s)[static_cast<std::ptrdiff_t>(columns_[s].below) - 1]);
      m_ = previous;
      below_ = upto_ = 0;
      for (std::size_t s = 0; s < side_; ++s) {
        Column& c = columns_[s];
        const float* a = valuesOf(s);
        c.upto = c.below;
        c.below = 0;
        for (std::size_t k = 0; k < c.size; ++k) c.below += a[k] < m_ ? 1u : 0u;
        below_ += c.below;
        upto_ += c.upto;
      }
    }
  }

  const DepthImage& depth_;
  const InstanceMask& mask_;
  int r_;
  std::size_t side_, window_, stride_;
  int u_ = -1, v_ = -1;
  std::uint32_t id_ = 0;
  float m_ = 0;
  std::size_t n_ = 0, below_ = 0, upto_ = 0;  // over the window: values, < m_, <= m_
  std::vector<float> values_;                 // side_ slots of stride_ floats
  std::vector<Column> columns_;               // by slot
};

std::string objectName(const SceneDescription& scene, std::uint32_t id) {
  if (const SceneObject* o = scene.findObject(id); o && !o->name.empty()) return o->name;
  return "obj_" + std::to_string(id);
}

}  // namespace

namespace {


// The mask pixels the cloud's points stand for (ObjectCloud::weights; without, one each).
double pixelsOf(const ObjectCloud& cloud) {
  if (cloud.weights.size() != static_cast<std::size_t>(cloud.points_base.cols())) return static_cast<double>(cloud.points_base.cols());
  double sum = 0;
  for (const float w : cloud.weights) sum += w;
  return sum;
}

// A pixel that survives the rejection tests, with its (median-filtered) depth.
struct Accepted {
  int u, v;
  float z;
  bool ring = false;  // in the ring at the mask's edge (lifted whatever the stride)
};

// What every band of a view needs: its edge band, and the ids of its mask (sorted, without 0)
// with their pixel counts.
struct ViewMasks {
  std::vector<MaskRegion> regions;  // regionsWithDepths
  cv::Mat band;
  cv::Mat border;  // object_stride_px > 1: pixels lifted whatever their column and row
  std::vector<std::uint32_t> ids;
  std::vector<std::size_t> pixels;
};


ViewMasks prepareView(const View& view, const PipelineOptions& options) {
  ViewMasks out;
  if (options.erode_px > 0) out.band = edgeBand(view.mask, options.erode_px);
  if (options.object_stride_px > 1) {
    // the erosion band grown by object_border_px (rectangles dilate additively: the same as
    // edgeBand with the larger radius, without its comparisons again)
    const int grow = options.object_border_px, k = 2 * grow + 1;
    if (!out.band.empty() && grow > 0)
      cv::dilate(out.band, out.border, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(k, k)));
    else if (!out.band.empty())
      out.border = out.band;
    else
      out.border = edgeBand(view.mask, 1 + grow);
  }
  // one pass over the mask for its ids, their rectangles and their valid depths
  out.regions = regionsWithDepths(view, options);
  out.ids.reserve(out.regions.size());
  out.pixels.reserve(out.regions.size());
  for (const MaskRegion& r : out.regions) {
    out.ids.push_back(r.id);
    out.pixels.push_back(r.pixels);
  }
  return out;
}

// The surviving pixels of rows [v0, v1) of a view, by slot of ViewMasks::ids, in raster order.
struct Rows {
  std::vector<std::vector<Accepted>> accepted;
  // per slot, the mask pixels looked at: in the ring at the edge (all of them), and outside it on
  // the sampled columns and rows (all pixels without a stride)
  std::vector<std::size_t> lattice_looked, ring_looked;
  std::vector<Accepted> background;
  std::size_t rejected_range = 0, rejected_edge = 0, rejected_flying = 0;
};

Rows selectRows(const View& view, const ViewMasks& masks, const PipelineOptions& options, int v0, int v1) {
  const DepthImage& depth = view.depth;
  const InstanceMask& mask = view.mask;
  const std::size_t width = static_cast<std::size_t>(std::max(0, depth.width));
  Rows out;
  out.accepted.resize(masks.ids.size());
  out.lattice_looked.assign(masks.ids.size(), 0);
  out.ring_looked.assign(masks.ids.size(), 0);
  // room for the band's share of each id's pixels (a guess: ids are not spread evenly over rows)
  const int height = std::max(1, depth.height);
  for (std::size_t k = 0; k < masks.ids.size(); ++k)
    out.accepted[k].reserve(masks.pixels[k] * static_cast<std::size_t>(v1 - v0) / static_cast<std::size_t>(height));
  const int stride = std::max(1, options.background_stride_px);
  const int object_stride = std::max(1, options.object_stride_px);
  const bool want_background = options.detect_plane && !options.table;
  WindowMedian median(depth, mask, std::max(0, options.depth_median_px));
  const auto consider = [&](int u, int v, std::int32_t slot, bool ring = false) {
    const std::size_t i = static_cast<std::size_t>(v) * width + static_cast<std::size_t>(u);
    float z = depth.depth_m[i];
    if (!(z > 0)) return;
    if (z < options.depth_min_m || z > options.depth_max_m) {
      ++out.rejected_range;
      return;
    }
    if (!masks.band.empty() && masks.band.at<std::uint8_t>(v, u)) {
      if (slot >= 0) ++out.rejected_edge;
      return;
    }
    if (isFlying(depth, u, v, z, options)) {
      if (slot >= 0) ++out.rejected_flying;
      return;
    }
    if (slot < 0) {
      out.background.push_back({u, v, z});
      return;
    }
    if (options.depth_median_px > 0) z = median(u, v);
    out.accepted[static_cast<std::size_t>(slot)].push_back({u, v, z, ring});
  };
  // along each row, runs of one id: a background run is visited only at the sampled columns of
  // the sampled rows (the plane needs background sparsely), an object run at every pixel
  for (int v = v0; v < v1; ++v) {
    // only the plane search uses the background (live mode knows the table after its first set)
    const bool background_row = want_background && v % stride == 0;
    const bool object_row = v % object_stride == 0;
    const std::uint8_t* border = masks.border.empty() ? nullptr : masks.border.ptr<std::uint8_t>(v);
    if (!background_row && !object_row && !border) continue;
    const std::uint32_t* row_ids = mask.ids.data() + static_cast<std::size_t>(v) * width;
    for (int u = 0; u < depth.width;) {
      const std::uint32_t id = row_ids[u];
      int end = u + 1;
      while (end < depth.width && row_ids[end] == id) ++end;
      if (id != 0) {
        const auto slot = static_cast<std::int32_t>(std::lower_bound(masks.ids.begin(), masks.ids.end(), id) -
                                                    masks.ids.begin());
        const auto k = static_cast<std::size_t>(slot);
        if (border) {
          for (int x = u; x < end; ++x) {
            // every ring pixel is looked at and stands for itself, on the stride or not
            const bool ring = border[x] != 0;
            if (!ring && !(object_row && x % object_stride == 0)) continue;
            consider(x, v, slot, ring);
            ++(ring ? out.ring_looked : out.lattice_looked)[k];
          }
        } else if (object_row) {
          for (int x = (u + object_stride - 1) / object_stride * object_stride; x < end; x += object_stride)
            consider(x, v, slot), ++out.lattice_looked[k];
        }
      } else if (background_row) {
        for (int x = (u + stride - 1) / stride * stride; x < end; x += stride) consider(x, v, -1);
      }
      u = end;
    }
  }
  return out;
}

// Lift pixels into columns first.. of *to: through the camera's ray table when it has one, else
// pinhole (with skew) in closed form, or through the camera model when it is distorted.
void liftInto(const SceneCamera& camera, const RayTable* rays, const std::vector<Accepted>& from, Eigen::Matrix3Xd* to,
              Eigen::Index first, std::vector<float>* weights = nullptr, float lattice_weight = 1.0f) {
  const Eigen::Isometry3d& T_base_camera = camera.model.T_base_camera;
  const bool distorted = camera.model.hasDistortion();
  const double fx = camera.model.fx(), fy = camera.model.fy();
  const double cx = camera.model.cx(), cy = camera.model.cy();
  const double skew = camera.model.K(0, 1);
  const std::size_t width = static_cast<std::size_t>(camera.model.width);
  for (std::size_t k = 0; k < from.size(); ++k) {
    const int u = from[k].u, v = from[k].v;
    const double z = from[k].z;
    Eigen::Vector3d p_camera;
    if (rays) {
      // CameraModel::unproject's arithmetic: the same bits
      const Eigen::Vector2d& xy = rays->xy[static_cast<std::size_t>(v) * width + static_cast<std::size_t>(u)];
      p_camera = Eigen::Vector3d(xy.x() * z, xy.y() * z, z);
    } else if (distorted) {
      p_camera = camera.model.unproject(Eigen::Vector2d(u, v), z);
    } else {
      const double y = (v - cy) / fy;
      p_camera = Eigen::Vector3d(((u - cx) - skew * y) / fx * z, y * z, z);
    }
    to->col(first + static_cast<Eigen::Index>(k)) = T_base_camera * p_camera;
    if (weights) (*weights)[static_cast<std::size_t>(first) + k] = from[k].ring ? 1.0f : lattice_weight;
  }
}

// Removes the columns with a non-finite entry, keeping the order; returns how many went.
std::size_t dropNonFiniteColumns(Eigen::Matrix3Xd* m, std::vector<float>* weights = nullptr) {
  Eigen::Index kept = 0;
  for (Eigen::Index c = 0; c < m->cols(); ++c) {
    if (!m->col(c).allFinite()) continue;
    if (kept != c) {
      m->col(kept) = m->col(c);
      if (weights) (*weights)[static_cast<std::size_t>(kept)] = (*weights)[static_cast<std::size_t>(c)];
    }
    ++kept;
  }
  if (weights) weights->resize(static_cast<std::size_t>(kept));
  const auto dropped = static_cast<std::size_t>(m->cols() - kept);
  if (dropped) m->conservativeResize(3, kept);
  return dropped;
}

// One view's counts of pixels looked at, summed over its bands, and what a lifted point stands for.
struct Sampling {
  std::vector<std::size_t> lattice_looked, ring_looked;
  void add(const Rows& r) {
    const auto sum = [](std::vector<std::size_t>* to, const std::vector<std::size_t>& from) {
      to->resize(from.size(), 0);
      for (std::size_t k = 0; k < from.size(); ++k) (*to)[k] += from[k];
    };
    sum(&lattice_looked, r.lattice_looked);
    sum(&ring_looked, r.ring_looked);
  }
  // The mask pixels a point of slot k outside the ring stands for: the ring and the rest are two
  // strata, every ring pixel looked at (standing for itself), the sampled ones sharing the mask
  // pixels outside the ring. 1 without a stride.
  double latticeWeight(std::size_t k, std::size_t mask_pixels) const {
    if (k >= lattice_looked.size() || lattice_looked[k] == 0) return 1.0;
    const double outside_ring = static_cast<double>(mask_pixels) - static_cast<double>(ring_looked[k]);
    return std::max(1.0, outside_ring / static_cast<double>(lattice_looked[k]));
  }
};

// Rows per task: views come in bands so that two or more threads share out three views evenly
// (a whole view per thread left one thread with two); bands see the whole view, and the median
// starts afresh on every row anyway, so banding changes no value.
constexpr int kBandRows = 48;

// liftView for several views at once, their bands shared out over options.threads: select per
// band, then allocate every matrix at its final size, then lift each band into its columns.
std::vector<LiftedView> liftViews(const std::vector<const SceneCamera*>& cameras, const std::vector<const View*>& views,
                                  const PipelineOptions& options, const std::vector<const RayTable*>& rays = {},
                                  ViewRegions* regions = nullptr) {
  std::vector<ViewMasks> masks(views.size());
  parallelFor(views.size(), options.threads, [&](std::size_t i) { masks[i] = prepareView(*views[i], options); });
  if (regions) {
    regions->resize(views.size());
    for (std::size_t i = 0; i < views.size(); ++i) (*regions)[i] = masks[i].regions;
  }
  struct Band {
    std::size_t view;
    int v0, v1;
  };
  std::vector<Band> bands;
  for (std::size_t i = 0; i < views.size(); ++i)
    for (int v0 = 0; v0 < views[i]->depth.height; v0 += kBandRows)
      bands.push_back({i, v0, std::min(views[i]->depth.height, v0 + kBandRows)});
  std::vector<Rows> rows(bands.size());
  parallelFor(bands.size(), options.threads, [&](std::size_t b) {
    rows[b] = selectRows(*views[bands[b].view], masks[bands[b].view], options, bands[b].v0, bands[b].v1);
  });

  // where each band's points go: bands in row order, so each id's points stay in raster order
  std::vector<LiftedView> out(views.size());
  std::vector<Sampling> samplings(views.size());
  std::vector<std::vector<Eigen::Index>> first(bands.size());  // per band: per slot, then background
  std::vector<std::vector<Eigen::Index>> count(views.size());
  for (std::size_t i = 0; i < views.size(); ++i) count[i].assign(masks[i].ids.size() + 1, 0);
  for (std::size_t b = 0; b < bands.size(); ++b) {
    std::vector<Eigen::Index>& c = count[bands[b].view];
    LiftedView& l = out[bands[b].view];
    first[b] = c;
    for (std::size_t k = 0; k < rows[b].accepted.size(); ++k) c[k] += static_cast<Eigen::Index>(rows[b].accepted[k].size());
    c.back() += static_cast<Eigen::Index>(rows[b].background.size());
    Sampling& sampling = samplings[bands[b].view];
    sampling.add(rows[b]);
    l.rejected_range += rows[b].rejected_range;
    l.rejected_edge += rows[b].rejected_edge;
    l.rejected_flying += rows[b].rejected_flying;
  }
  for (std::size_t i = 0; i < views.size(); ++i) {
    LiftedView& l = out[i];
    l.camera_index = views[i]->camera_index;
    l.ids = std::move(masks[i].ids);
    l.mask_pixels = std::move(masks[i].pixels);
    l.weights.resize(l.ids.size());
    for (std::size_t k = 0; k < l.ids.size(); ++k) l.weights[k].resize(static_cast<std::size_t>(count[i][k]));
    l.points.resize(l.ids.size());  // every id of the mask, even with no valid depth
    for (std::size_t k = 0; k < l.ids.size(); ++k) l.points[k].resize(3, count[i][k]);
    l.background.resize(3, count[i].back());
  }
  parallelFor(bands.size(), options.threads, [&](std::size_t b) {
    const SceneCamera& camera = *cameras[bands[b].view];
    const RayTable* table = bands[b].view < rays.size() ? rays[bands[b].view] : nullptr;
    LiftedView& l = out[bands[b].view];
    for (std::size_t k = 0; k < rows[b].accepted.size(); ++k)
      liftInto(camera, table, rows[b].accepted[k], &l.points[k], first[b][k], &l.weights[k],
               static_cast<float>(samplings[bands[b].view].latticeWeight(k, l.mask_pixels[k])));
    liftInto(camera, table, rows[b].background, &l.background, first[b].back());
  });
  // a distorted camera's model has no ray for some pixels (a fisheye beyond 90 degrees, a
  // plumb-bob polynomial past its fold): such a depth is outside what the model can place
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (!cameras[i]->model.hasDistortion()) continue;
    LiftedView& l = out[i];
    for (std::size_t k = 0; k < l.points.size(); ++k) l.rejected_range += dropNonFiniteColumns(&l.points[k], &l.weights[k]);
    l.rejected_range += dropNonFiniteColumns(&l.background);
  }
  return out;
}

}  // namespace

LiftedView liftView(const SceneCamera& camera, const View& view, const PipelineOptions& options, const RayTable* rays) {
  const RayTable* table = rays && rays->matches(camera.model) && view.depth.width == camera.model.width &&
                                  view.depth.height == camera.model.height
                              ? rays
                              : nullptr;
  return std::move(liftViews({&camera}, {&view}, options, {table}).front());
}

std::vector<ObjectCloud> fuseObjects(const SceneDescription& scene, const std::vector<LiftedView>& views) {
  std::map<std::uint32_t, ObjectCloud> clouds;
  std::map<std::uint32_t, Eigen::Index> counts;
  for (const auto& view : views)
    for (std::size_t i = 0; i < view.ids.size(); ++i) counts[view.ids[i]] += view.points[i].cols();
  for (const auto& [id, n] : counts) {
    ObjectCloud& c = clouds[id];
    c.id = id;
    c.name = objectName(scene, id);
    c.role = scene.role(id);
    if (const SceneObject* o = scene.findObject(id)) c.margin_m = o->margin_m;
    c.points_base.resize(3, n);
    c.raw_points = 0;
  }
  for (const auto& view : views) {
    for (std::size_t i = 0; i < view.ids.size(); ++i) {
      ObjectCloud& c = clouds[view.ids[i]];
      if (i < view.mask_pixels.size()) c.mask_pixels += view.mask_pixels[i];
      const Eigen::Index n = view.points[i].cols();
      if (n == 0) continue;
      if (i < view.weights.size() && view.weights[i].size() == static_cast<std::size_t>(n))
        c.weights.insert(c.weights.end(), view.weights[i].begin(), view.weights[i].end());
      else
        c.weights.insert(c.weights.end(), static_cast<std::size_t>(n), 1.0f);
      c.points_base.middleCols(static_cast<Eigen::Index>(c.raw_points), n) = view.points[i];
      c.raw_points += static_cast<std::size_t>(n);
      if (std::find(c.views.begin(), c.views.end(), view.camera_index) == c.views.end())
        c.views.push_back(view.camera_index);
    }
  }
  std::vector<ObjectCloud> out;
  for (auto& [id, c] : clouds) {
    std::sort(c.views.begin(), c.views.end());
    out.push_back(std::move(c));
  }
  return out;
}

double freeSpaceBelow(const ObjectCloud& cloud, const constraints::Plane& table, const SceneDescription& scene,
                      const std::vector<View>& views) {
  const Eigen::Matrix3Xd& pts = cloud.fit_points.cols() > 0 ? cloud.fit_points : cloud.points_base;
  if (pts.cols() == 0) return 0.0;
  const Eigen::RowVectorXd height = table.normal.transpose() * pts;
  const double lowest = height.minCoeff() - table.offset_m;
  if (lowest <= 0) return 0.0;
  // samples: the cloud's points pushed down into the gap, at a quarter, half and three quarters
  // of it (sub-sampled to at most ~300 columns)
  const Eigen::Index step = std::max<Eigen::Index>(1, pts.cols() / 300);
  std::size_t tested = 0, free = 0;
  for (Eigen::Index i = 0; i < pts.cols(); i += step) {
    const double h = height[i] - table.offset_m;
    for (double f : {0.25, 0.5, 0.75}) {
      const Eigen::Vector3d sample = pts.col(i) - (h - f * lowest) * table.normal;
      bool seen_free = false, seen_at_all = false;
      for (const auto& view : views) {
        const auto& camera = scene.cameras[view.camera_index].model;
        const Eigen::Vector3d p_camera = camera.T_base_camera.inverse() * sample;
        if (p_camera.z() <= 0) continue;
        const auto px = camera.project(p_camera);
        if (!px) continue;
        const int u = static_cast<int>(std::lround(px->x())), v = static_cast<int>(std::lround(px->y()));
        if (u < 0 || v < 0 || u >= view.depth.width || v >= view.depth.height) continue;
        const float z = view.depth.at(u, v);
        if (!(z > 0)) continue;
        seen_at_all = true;
        // the camera measured something behind the sample that is not this object: its ray went
        // through the sample, which is therefore empty space
        if (z > p_camera.z() + 0.02 && view.mask.at(u, v) != cloud.id) seen_free = true;
      }
      if (seen_at_all) ++tested;
      if (seen_free) ++free;
    }
  }
  return tested == 0 ? 0.0 : static_cast<double>(free) / static_cast<double>(tested);
}

namespace {

// fitObjectBox without the object's margin (the silhouettes are covered before it is added).
Result<BoxFit> fitPointsBox(const ObjectCloud& cloud, const std::optional<constraints::Plane>& table,
                            const PipelineOptions& options, bool support_occluded,
                            const Eigen::Matrix3d* R_hint = nullptr) {
  BoxFit fit;
  fit.id = cloud.id;
  fit.name = cloud.name;
  fit.method = options.box_method;
  fit.points = static_cast<std::size_t>(cloud.points_base.cols());
  fit.views = cloud.views.size();
  BoxFitOptions box_options;
  box_options.method = options.box_method;
  box_options.min_thickness_m = options.min_thickness_m;
  box_options.margin_m = 0.0;  // added after the box is grown to the raw points
  if (table) box_options.up_base = table->normal;

  const Eigen::Matrix3Xd& pts = cloud.fit_points.cols() > 0 ? cloud.fit_points : cloud.points_base;
  Eigen::Matrix3Xd fit_points;
  bool complete = false;
  if (table && options.support_completion && pts.cols() > 0) {
    const Eigen::RowVectorXd height = table->normal.transpose() * cloud.points_base;
    const double lowest = height.minCoeff() - table->offset_m;
    fit.gap_to_table_m = lowest;
    // objects standing on the table, or possibly standing on it (nothing seen below them); an
    // object seen hovering (free space below it) keeps its seen extent
    complete = lowest <= options.support_gap_m || support_occluded;
    fit.support_occluded = complete && lowest > options.support_gap_m;
    if (complete) {
      // The unseen bottom: the points' footprint on the table. Fitting the box to the points and
      // their projections makes it reach the table for any object orientation.
      fit_points.resize(3, 2 * pts.cols());
      fit_points.leftCols(pts.cols()) = pts;
      for (Eigen::Index i = 0; i < pts.cols(); ++i) {
        const double h = table->normal.dot(pts.col(i)) - table->offset_m + options.support_depth_m;
        fit_points.col(pts.cols() + i) = pts.col(i) - h * table->normal;
      }
    }
  }
  auto box = fitBox(complete ? fit_points : pts, box_options);
  if (!box) {
    Diagnostics errors = box.errors();
    for (auto& e : errors) e.message = "object " + cloud.name + ": " + e.message;
    return errors;
  }
  OrientedBox b = *box;
  if (R_hint && R_hint->allFinite()) {
    // the previous frame's orientation, when a box of the same points in it is within
    // orientation_keep of the smallest: an object whose boxes fit alike in many orientations (a
    // can about its axis) keeps one instead of following the noise
    const Eigen::Matrix3Xd& used = complete ? fit_points : pts;
    const Eigen::Matrix3Xd local = R_hint->transpose() * used;
    const Eigen::Vector3d lo = local.rowwise().minCoeff(), hi = local.rowwise().maxCoeff();
    const Eigen::Vector3d size = (hi - lo).cwiseMax(options.min_thickness_m);
    if (size.prod() <= (1 + options.orientation_keep) * b.size_m.prod()) {
      b.R_base_box = *R_hint;
      b.center_base = *R_hint * ((lo + hi) / 2);
      b.size_m = size;
    }
  }
  // The centroids of the voxels lie inside the hull of their points, not around it: grow the box
  // along its own axes until it holds every inlier point (at most half a voxel diagonal).
  if (cloud.points_base.cols() > 0) {
    const Eigen::Matrix3Xd local =
        b.R_base_box.transpose() * (cloud.points_base.colwise() - b.center_base);
    const Eigen::Vector3d lo = local.rowwise().minCoeff().cwiseMin(-b.size_m / 2);
    const Eigen::Vector3d hi = local.rowwise().maxCoeff().cwiseMax(b.size_m / 2);
    b.center_base += b.R_base_box * ((lo + hi) / 2);
    b.size_m = hi - lo;
  }
  fit.completed = complete;
  fit.box = b;
  return fit;
}

}  // namespace

Result<BoxFit> fitObjectBox(const ObjectCloud& cloud, const std::optional<constraints::Plane>& table,
                            const PipelineOptions& options, bool support_occluded, const Eigen::Matrix3d* R_hint) {
  auto fit = fitPointsBox(cloud, table, options, support_occluded, R_hint);
  if (fit) fit->box.size_m.array() += 2 * cloud.margin_m;
  return fit;
}

namespace {

std::string percent(double share) {
  char s[16];
  std::snprintf(s, sizeof s, "%.0f%%", 100 * share);
  return s;
}

}  // namespace

Diagnostics checkPipelineOptions(const PipelineOptions& o) {
  Diagnostics out;
  const auto bad = [&](const char* key, const std::string& what) { out.push_back({"", 0, 0, key, what}); };
  const auto num = [](double v) {
    std::ostringstream text;
    text << v;
    return text.str();
  };
  // finite numbers at least `lo` (strictly above it when `strict`)
  const auto atLeast = [&](const char* key, double v, double lo, bool strict) {
    if (!std::isfinite(v) || v < lo || (strict && v == lo))
      bad(key, "must be a finite number " + std::string(strict ? "> " : ">= ") + num(lo) +
                   ", not " + num(v));
  };
  const auto share = [&](const char* key, double v) {
    if (!(v >= 0 && v <= 1)) bad(key, "must be a share in [0, 1], not " + num(v));
  };
  const auto count = [&](const char* key, long long v, long long lo) {
    if (v < lo) bad(key, "must be >= " + std::to_string(lo) + ", not " + std::to_string(v));
  };
  count("erode_px", o.erode_px, 0);
  atLeast("depth_min_m", o.depth_min_m, 0, false);
  atLeast("depth_max_m", o.depth_max_m, 0, true);
  if (std::isfinite(o.depth_min_m) && std::isfinite(o.depth_max_m) && !(o.depth_max_m > o.depth_min_m))
    bad("depth_max_m", "must exceed depth_min_m (" + num(o.depth_min_m) + "), not " +
                           num(o.depth_max_m));
  atLeast("discontinuity_abs_m", o.discontinuity_abs_m, 0, false);
  atLeast("discontinuity_rel", o.discontinuity_rel, 0, false);
  count("depth_median_px", o.depth_median_px, 0);
  count("consistency_mask_px", o.consistency_mask_px, 0);
  atLeast("consistency_depth_abs_m", o.consistency_depth_abs_m, 0, false);
  atLeast("consistency_depth_rel", o.consistency_depth_rel, 0, false);
  if (!std::isfinite(o.table_band_m)) bad("table_band_m", "must be a finite number, not " + num(o.table_band_m));
  atLeast("cluster_cell_m", o.cluster_cell_m, 0, false);
  share("cluster_min_share", o.cluster_min_share);
  atLeast("orientation_keep", o.orientation_keep, 0, false);
  share("min_depth_share", o.min_depth_share);
  count("hull_mask_px", o.hull_mask_px, 0);
  atLeast("hull_step_m", o.hull_step_m, 0, true);
  count("hull_stride_px", o.hull_stride_px, 1);
  count("silhouette_min_component_px", o.silhouette_min_component_px, 0);
  atLeast("silhouette_dilate_px", o.silhouette_dilate_px, 0, false);
  atLeast("voxel_m", o.voxel_m, 0, false);
  count("outlier_neighbours", o.outlier_neighbours, 0);
  atLeast("outlier_stddev", o.outlier_stddev, 0, true);
  atLeast("plane_threshold_m", o.plane_threshold_m, 0, true);
  count("background_stride_px", o.background_stride_px, 1);
  count("object_stride_px", o.object_stride_px, 1);
  count("object_border_px", o.object_border_px, 0);
  atLeast("min_thickness_m", o.min_thickness_m, 0, false);
  atLeast("support_gap_m", o.support_gap_m, 0, false);
  share("free_space_fraction", o.free_space_fraction);
  atLeast("support_depth_m", o.support_depth_m, 0, false);
  atLeast("clearance_m", o.clearance_m, 0, false);
  count("threads", o.threads, 0);
  if (o.table) {
    if (!o.table->normal.allFinite() || std::abs(o.table->normal.norm() - 1) > 1e-6)
      bad("table.normal", "must be a finite unit vector");
    if (!std::isfinite(o.table->offset_m)) bad("table.offset_m", "must be a finite number");
  }
  if (o.workspace) {
    if (!o.workspace->min_m.allFinite() || !o.workspace->max_m.allFinite())
      bad("workspace", "min_m and max_m must be finite");
    else if ((o.workspace->min_m.array() > o.workspace->max_m.array()).any())
      bad("workspace", "min_m must not exceed max_m on any axis");
  }
  return out;
}

bool RayTable::matches(const calib::CameraModel& model) const {
  return intrinsics.width == model.width && intrinsics.height == model.height && intrinsics.K == model.K &&
         intrinsics.distortion_model == model.distortion_model && intrinsics.distortion == model.distortion &&
         xy.size() == static_cast<std::size_t>(std::max(0, model.width)) * static_cast<std::size_t>(std::max(0, model.height));
}

std::shared_ptr<const RayTable> makeRayTable(const calib::CameraModel& model) {
  auto table = std::make_shared<RayTable>();
  table->intrinsics = model;
  table->intrinsics.T_base_camera = Eigen::Isometry3d::Identity();
  const int width = std::max(0, model.width), height = std::max(0, model.height);
  table->xy.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height));
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u)
      table->xy[static_cast<std::size_t>(v) * static_cast<std::size_t>(width) + static_cast<std::size_t>(u)] =
          model.undistortNormalized(Eigen::Vector2d(u, v));
  return table;
}

PipelineCache makePipelineCache(const SceneDescription& scene) {
  PipelineCache cache;
  cache.rays.resize(scene.cameras.size());
  for (std::size_t i = 0; i < scene.cameras.size(); ++i)
    if (scene.cameras[i].model.hasDistortion() && scene.cameras[i].model.check().empty())
      cache.rays[i] = makeRayTable(scene.cameras[i].model);
  return cache;
}

Result<SceneResult> runScenePipeline(const SceneDescription& scene, const std::vector<View>& views,
                                     const PipelineOptions& options, const PipelineCache* cache) {
  if (Diagnostics problems = checkPipelineOptions(options); !problems.empty()) {
    for (auto& d : problems) d.key = "options." + d.key;
    return problems;
  }
  if (views.empty()) return Diagnostics{{scene.root_dir, 0, 0, "frames", "the scene has no views"}};
  SceneResult result;
  for (const auto& camera : scene.cameras) result.camera_names.push_back(camera.model.name);

  // lift
  auto t0 = Clock::now();
  for (const auto& view : views)
    if (view.camera_index >= scene.cameras.size())
      return Diagnostics{{scene.root_dir, 0, 0, "cameras", "a view refers to camera " +
                                                             std::to_string(view.camera_index) + " of " +
                                                             std::to_string(scene.cameras.size())}};
  std::vector<const SceneCamera*> cameras;
  std::vector<const View*> view_pointers;
  std::vector<const RayTable*> rays;
  for (const auto& view : views) {
    const SceneCamera& camera = scene.cameras[view.camera_index];
    cameras.push_back(&camera);
    view_pointers.push_back(&view);
    const RayTable* table = nullptr;
    if (cache && view.camera_index < cache->rays.size() && cache->rays[view.camera_index] &&
        cache->rays[view.camera_index]->matches(camera.model) && view.depth.width == camera.model.width &&
        view.depth.height == camera.model.height)
      table = cache->rays[view.camera_index].get();
    rays.push_back(table);
  }
  ViewRegions regions;  // each view's ids, their rectangles and valid depths, from the lifting's scan
  std::vector<LiftedView> lifted = liftViews(cameras, view_pointers, options, rays, &regions);
  result.times.lift_ms = msSince(t0);

  // views must agree: points another camera contradicts go (perception/README.md#views-must-agree)
  t0 = Clock::now();
  std::vector<std::size_t> camera_list;
  for (const auto& view : views)
    if (std::find(camera_list.begin(), camera_list.end(), view.camera_index) == camera_list.end())
      camera_list.push_back(view.camera_index);
  if (options.multiview_consistency && camera_list.size() > 1)
    result.rejections = enforceConsistency(scene, views, &lifted, options);
  const auto depth_counts = mergeDepthShares(regions);
  result.times.consistency_ms = msSince(t0);

  // table plane, from the points outside every mask
  t0 = Clock::now();
  if (options.table) {
    result.table = options.table;
  } else if (options.detect_plane) {
    Eigen::Index n = 0;
    for (const auto& l : lifted) n += l.background.cols();
    Eigen::Matrix3Xd background(3, n);
    Eigen::Vector3d viewpoint = Eigen::Vector3d::Zero();
    Eigen::Index k = 0;
    for (const auto& l : lifted) {
      background.middleCols(k, l.background.cols()) = l.background;
      k += l.background.cols();
      viewpoint += scene.cameras[l.camera_index].model.T_base_camera.translation();
    }
    viewpoint /= static_cast<double>(lifted.size());
    std::size_t inliers = 0;
    auto plane = detectPlane(background, viewpoint, options, &inliers);
    if (plane) {
      result.table = *plane;
      result.table->name = "table";
      result.table_inliers = inliers;
    } else {
      result.warnings.push_back("no table plane found (" + plane.errors().front().message +
                                "); boxes are not completed down to a support");
    }
  }
  result.times.plane_ms = msSince(t0);

  // fuse; what lies on or under the table is the table's; an object only one camera sees keeps
  // its nearest depth cluster (the rest is what its mask shows behind it)
  t0 = Clock::now();
  result.clouds = fuseObjects(scene, lifted);
  for (auto& cloud : result.clouds) {
    for (const auto& [id, shares] : depth_counts)
      if (id == cloud.id) cloud.shares = shares;
    std::vector<std::size_t> seeing;
    for (const auto& l : lifted)
      if (std::binary_search(l.ids.begin(), l.ids.end(), cloud.id) &&
          std::find(seeing.begin(), seeing.end(), l.camera_index) == seeing.end())
        seeing.push_back(l.camera_index);
    cloud.cameras_seeing = seeing.size();
  }
  parallelFor(result.clouds.size(), options.threads, [&](std::size_t i) {
    ObjectCloud& cloud = result.clouds[i];
    if (result.table && cloud.points_base.cols() > 0) {
      const Eigen::RowVectorXd h = result.table->normal.transpose() * cloud.points_base;
      Eigen::Index kept = 0;
      for (Eigen::Index c = 0; c < cloud.points_base.cols(); ++c) {
        if (h[c] - result.table->offset_m < options.table_band_m) continue;
        if (kept != c) {
          cloud.points_base.col(kept) = cloud.points_base.col(c);
          if (!cloud.weights.empty()) cloud.weights[static_cast<std::size_t>(kept)] = cloud.weights[static_cast<std::size_t>(c)];
        }
        ++kept;
      }
      cloud.points_base.conservativeResize(3, kept);
      if (!cloud.weights.empty()) cloud.weights.resize(static_cast<std::size_t>(kept));
    }
    if (cloud.views.size() == 1 && cloud.cameras_seeing == 1)
      keepNearestCluster(&cloud, scene.cameras[cloud.views.front()].model, options);
    // with a stride, a point stands for several mask pixels
    cloud.shares.consistent_points = static_cast<std::size_t>(std::llround(pixelsOf(cloud)));
    cloud.weights.clear();  // cleaning reorders the points
  });
  result.times.fuse_ms = msSince(t0);

  // clean
  t0 = Clock::now();
  // the largest clouds first, so that no thread starts a large one when the others are done
  std::vector<std::size_t> by_size(result.clouds.size());
  for (std::size_t i = 0; i < by_size.size(); ++i) by_size[i] = i;
  std::stable_sort(by_size.begin(), by_size.end(), [&](std::size_t a, std::size_t b) {
    return result.clouds[a].raw_points > result.clouds[b].raw_points;
  });
  parallelFor(by_size.size(), options.threads, [&](std::size_t i) { cleanCloud(&result.clouds[by_size[i]], options); });
  result.times.clean_ms = msSince(t0);

  // boxes: from points where the depth holds up, from the visual hull where it does not; then
  // grown to cover the silhouettes, and the margin added
  t0 = Clock::now();
  const auto enough = [&](const ObjectCloud& cloud) {
    return static_cast<double>(cloud.shares.consistent_points) >= static_cast<double>(options.min_points);
  };
  const auto wantsHull = [&](const ObjectCloud& cloud) {
    return !enough(cloud) || cloud.shares.consistent() < options.min_depth_share;
  };
  std::vector<std::optional<Result<BoxFit>>> fits(result.clouds.size());
  std::vector<double> hull_ms(result.clouds.size(), 0.0), cover_ms(result.clouds.size(), 0.0);
  parallelFor(result.clouds.size(), options.threads, [&](std::size_t i) {
    const ObjectCloud& cloud = result.clouds[i];
    if (cloud.role != ObjectRole::kObstacle) return;
    const OrientedBox* within = nullptr;
    if (cache)
      for (const auto& [id, region] : cache->regions)
        if (id == cloud.id) within = &region;
    // a mask too small for a box of its own still bounds a tracked object inside its region:
    // skipped, the object is held and grown, and forgotten while the arm hides it
    if (wantsHull(cloud) && cloud.shares.mask_pixels < options.min_points && !within) return;
    BoxFit fit;
    constraints::BoxSource source;
    source.valid_depth_share = cloud.shares.valid();
    source.consistent_depth_share = std::min(source.valid_depth_share, cloud.shares.consistent());
    if (wantsHull(cloud)) {
      const auto th = Clock::now();
      PipelineOptions serial = options;
      serial.threads = 1;  // already one object per thread
      auto hull = visualHull(scene, views, cloud.id, result.table, options.workspace, serial, &regions, within);
      if (!hull && within) {
        if (cloud.shares.mask_pixels < options.min_points) return;  // held, as any mask this small
        hull = visualHull(scene, views, cloud.id, result.table, options.workspace, serial, &regions);
      }
      if (!hull) {
        fits[i] = Result<BoxFit>(Diagnostic{scene.root_dir, 0, 0, "objects",
                                            "object " + cloud.name + ": " + hull.errors().front().message});
        return;
      }
      BoxFitOptions box_options;
      box_options.method = options.box_method;
      box_options.min_thickness_m = options.min_thickness_m;
      if (result.table) box_options.up_base = result.table->normal;
      auto box = fitBox(hull->samples_base, box_options);
      if (!box) {
        fits[i] = Result<BoxFit>(Diagnostic{scene.root_dir, 0, 0, "objects",
                                            "object " + cloud.name + ": " + box.errors().front().message});
        return;
      }
      fit.id = cloud.id;
      fit.name = cloud.name;
      fit.method = options.box_method;
      fit.box = *box;
      fit.points = static_cast<std::size_t>(cloud.points_base.cols());
      fit.views = cloud.cameras_seeing;
      source.method = constraints::BoxSourceMethod::kHull;
      source.conservative = hull->constraining_cameras < 2;
      hull_ms[i] = msSince(th);
    } else {
      bool occluded = false;
      if (result.table && options.support_completion) {
        const double lowest =
            (result.table->normal.transpose() * cloud.points_base).minCoeff() - result.table->offset_m;
        if (lowest > options.support_gap_m)
          occluded = freeSpaceBelow(cloud, *result.table, scene, views) < options.free_space_fraction;
      }
      const Eigen::Matrix3d* hint = nullptr;
      if (cache)
        for (const auto& [id, R] : cache->orientations)
          if (id == cloud.id) hint = &R;
      auto points_fit = fitPointsBox(cloud, result.table, options, occluded, hint);
      if (!points_fit) {
        fits[i] = points_fit;
        return;
      }
      fit = *points_fit;
      source.method = constraints::BoxSourceMethod::kPoints;
    }
    if (options.silhouette_cover) {
      const auto tc = Clock::now();
      fit.silhouette_growth_m = coverSilhouettes(&fit.box, scene, views, cloud.id, options, &regions);
      // a side that moved by more than half a millimetre: the masks shaped the box
      if (source.method == constraints::BoxSourceMethod::kPoints && fit.silhouette_growth_m > 5e-4)
        source.method = constraints::BoxSourceMethod::kPointsAndSilhouette;
      cover_ms[i] = msSince(tc);
    }
    // the cameras whose masks hold the object: each lifted view already lists its mask's ids
    for (const auto& l : lifted) {
      const std::string& name = scene.cameras[l.camera_index].model.name;
      if (std::binary_search(l.ids.begin(), l.ids.end(), cloud.id) &&
          std::find(source.views.begin(), source.views.end(), name) == source.views.end())
        source.views.push_back(name);
    }
    std::sort(source.views.begin(), source.views.end());
    fit.box.size_m.array() += 2 * cloud.margin_m;
    fit.source = source;
    fits[i] = fit;
  });
  for (std::size_t i = 0; i < result.clouds.size(); ++i) {
    result.times.hull_ms += hull_ms[i];
    result.times.silhouette_ms += cover_ms[i];
  }
  for (std::size_t i = 0; i < result.clouds.size(); ++i) {
    const ObjectCloud& cloud = result.clouds[i];
    if (cloud.role != ObjectRole::kObstacle) continue;
    if (!fits[i]) {
      std::ostringstream w;
      w << "object " << cloud.name << " (id " << cloud.id << ") skipped: " << cloud.points_base.cols()
        << " points after cleaning and " << cloud.shares.mask_pixels << " mask pixels, fewer than "
        << options.min_points << " (too small for a box of points or of its visual hull)";
      result.warnings.push_back(w.str());
      continue;
    }
    const Result<BoxFit>& fit = *fits[i];
    if (!fit) {
      result.warnings.push_back(fit.errors().front().message);
      continue;
    }
    if (fit->source.method == constraints::BoxSourceMethod::kHull) {
      std::ostringstream w;
      w << "object " << cloud.name << " (id " << cloud.id << "): depth missing or wrong (valid "
        << percent(fit->source.valid_depth_share) << ", consistent " << percent(fit->source.consistent_depth_share)
        << " of " << cloud.shares.mask_pixels << " mask pixels; transparent, dark or specular?): ";
      if (fit->source.conservative)
        w << "bounded by the viewing cone of its mask in one camera down to the table (conservative)";
      else
        w << "bounded by the visual hull of its masks in " << fit->source.views.size() << " cameras";
      result.warnings.push_back(w.str());
    }
    result.fits.push_back(*fit);
  }
  result.times.boxes_ms = msSince(t0);

  // mask ids the scene does not declare are obstacles (perception/README.md#objects), but when the scene declares
  // its objects such an id is usually a mislabelled mask: say so
  if (!scene.objects.empty()) {
    for (const auto& c : result.clouds)
      if (!scene.findObject(c.id))
        result.warnings.push_back("mask id " + std::to_string(c.id) +
                                  " is not declared under objects in the scene; treated as an obstacle (" + c.name +
                                  ")");
  }
  // declared objects that no view saw are worth a warning: a missing obstacle is never silent
  for (const auto& o : scene.objects) {
    if (o.role != ObjectRole::kObstacle) continue;
    const bool seen = std::any_of(result.clouds.begin(), result.clouds.end(),
                                  [&](const ObjectCloud& c) { return c.id == o.id; });
    if (!seen)
      result.warnings.push_back("object " + (o.name.empty() ? std::to_string(o.id) : o.name) + " (id " +
                                std::to_string(o.id) + ") is in no mask of any view");
  }

  // the constraint set
  constraints::ConstraintSet& set = result.constraints;
  set.frame = scene.frame;
  set.source_scene = options.source_scene;
  set.margin_m = options.clearance_m;
  set.workspace = options.workspace;
  if (result.table) set.planes.push_back(*result.table);
  for (const auto& fit : result.fits) {
    constraints::Box b;
    b.name = fit.name;
    b.id = fit.id;
    b.center_m = fit.box.center_base;
    b.R_base_box = fit.box.R_base_box;
    b.size_m = fit.box.size_m;
    b.points = static_cast<long long>(fit.points);
    b.views = static_cast<long long>(fit.views);
    b.source = fit.source;
    set.boxes.push_back(b);
  }
  return result;
}

Result<std::vector<View>> loadViews(const SceneDescription& scene, const Progress& progress) {
  std::vector<View> views;
  Diagnostics errors;
  const std::size_t total = scene.cameras.size() * scene.frames.size();
  std::size_t done = 0;
  for (const auto& frame : scene.frames) {
    for (std::size_t c = 0; c < scene.cameras.size(); ++c) {
      if (progress) progress(done, total, scene.cameras[c].model.name + "/" + frame);
      auto view = loadView(scene, c, frame);
      if (view) {
        views.push_back(std::move(view).value());
      } else {
        for (const auto& e : view.errors()) errors.push_back(e);
      }
      ++done;
    }
  }
  if (progress) progress(done, total, "");
  if (!errors.empty()) return errors;
  if (views.empty()) return Diagnostics{{scene.root_dir, 0, 0, "frames", "the scene has no views"}};
  return views;
}

}  // namespace tangent::perception
