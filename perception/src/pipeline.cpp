#include "tangent/perception/pipeline.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

namespace tangent::perception {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// Pixels within `radius` of a change of id (including the background border) are unreliable:
// depth there mixes foreground and background, and SAM2 masks are a pixel or two off. Mark the
// id changes, then grow the marks by `radius` (one dilation for all ids at once).
cv::Mat edgeBand(const InstanceMask& mask, int radius) {
  cv::Mat edges(mask.height, mask.width, CV_8U, cv::Scalar(0));
  for (int v = 0; v < mask.height; ++v) {
    for (int u = 0; u < mask.width; ++u) {
      const std::uint32_t id = mask.at(u, v);
      const bool change = (u + 1 < mask.width && mask.at(u + 1, v) != id) ||
                          (v + 1 < mask.height && mask.at(u, v + 1) != id);
      if (change) {
        edges.at<std::uint8_t>(v, u) = 1;
        if (u + 1 < mask.width) edges.at<std::uint8_t>(v, u + 1) = 1;
        if (v + 1 < mask.height) edges.at<std::uint8_t>(v + 1, u) = 1;
      }
    }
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
// This runs for every surviving object pixel (~200k per scene); a selection per pixel was most of
// the lifting time. Pixels come in raster order, so the window's values are kept sorted and slid
// along the row: one column leaves, one column enters (each sorted, seven values for r = 3),
// merged in one pass. The window holds exactly the multiset a fresh gather would, so the median
// is the same value, not an approximation. A new row, another id or a jump of more than a
// window width starts the window afresh.
class WindowMedian {
 public:
  WindowMedian(const DepthImage& depth, const InstanceMask& mask, int r)
      : depth_(depth),
        mask_(mask),
        r_(r),
        side_(static_cast<std::size_t>(2 * r + 1)),
        window_(side_ * side_),
        sorted_(window_),
        next_(window_),
        columns_(side_ * (side_ + 2)),
        column_size_(side_ + 2) {}

  float operator()(int u, int v) {
    const std::uint32_t id = mask_.at(u, v);
    if (v != v_ || id != id_ || u <= u_ || u - u_ > 2 * r_ + 1) {
      restart(u, v, id);
    } else {
      while (u_ < u) slide();
    }
    if (2 * n_ < window_) return depth_.at(u, v);
    return sorted_[n_ / 2];
  }

 private:
  // The valid depths of id_ in column x of the window's rows, sorted (insertion sort of at most
  // 2r+1 values). Columns are kept in a ring of 2r+3 slots by x (the window, the entering column
  // and the leaving one, which must not share a slot): each is gathered once when it enters the
  // window and found again when it leaves.
  const float* column(int x, std::size_t* n) {
    if (x < 0 || x >= depth_.width) {
      *n = 0;
      return nullptr;
    }
    const std::size_t slot = static_cast<std::size_t>(x) % (side_ + 2);
    float* out = columns_.data() + slot * side_;
    if (column_x_[slot] == x) {
      *n = column_size_[slot];
      return out;
    }
    std::size_t count = 0;
    const std::size_t width = static_cast<std::size_t>(depth_.width);
    const float* z_col = depth_.depth_m.data() + static_cast<std::size_t>(x);
    const std::uint32_t* id_col = mask_.ids.data() + static_cast<std::size_t>(x);
    for (int y = std::max(0, v_ - r_); y <= std::min(depth_.height - 1, v_ + r_); ++y) {
      const float z = z_col[static_cast<std::size_t>(y) * width];
      if (!(z > 0) || id_col[static_cast<std::size_t>(y) * width] != id_) continue;
      std::size_t k = count++;
      for (; k > 0 && out[k - 1] > z; --k) out[k] = out[k - 1];
      out[k] = z;
    }
    column_x_[slot] = x;
    column_size_[slot] = count;
    *n = count;
    return out;
  }

  void restart(int u, int v, std::uint32_t id) {
    u_ = u;
    v_ = v;
    id_ = id;
    std::fill(column_x_.begin(), column_x_.end(), -1);  // the ring belongs to one row and id
    n_ = 0;
    for (int x = u - r_; x <= u + r_; ++x) {
      std::size_t n = 0;
      const float* c = column(x, &n);
      std::copy(c, c + n, sorted_.data() + n_);
      n_ += n;
    }
    std::sort(sorted_.begin(), sorted_.begin() + static_cast<std::ptrdiff_t>(n_));
  }

  // the number of a[0, n) below x; iterations are independent, so this vectorises
  static std::size_t countBelow(const float* a, std::size_t n, float x) {
    std::uint32_t c = 0;
    for (std::size_t i = 0; i < n; ++i) c += a[i] < x ? 1u : 0u;
    return c;
  }

  // The window moves one pixel right: drop column u - r, merge in column u + r + 1. Where each
  // leaving and entering value sits is found by counting (no chain of dependent loads and
  // unpredictable branches, which a two-pointer merge over the window is), then the window is
  // moved in at most 2r+2 contiguous pieces.
  void slide() {
    std::size_t n_out = 0, n_in = 0;
    const float* leaving = column(u_ - r_, &n_out);
    const float* entering = column(u_ + r_ + 1, &n_in);
    ++u_;
    float* a = sorted_.data();
    std::size_t n = n_;
    if (n_out > 0) {
      // leaving is a sub-multiset of the window: value j sits after the window's smaller values
      // and after the leaving values equal to it that come before it
      std::size_t* at = at_.data();
      for (std::size_t j = 0, equal = 0; j < n_out; ++j) {
        equal = j > 0 && leaving[j] == leaving[j - 1] ? equal + 1 : 0;
        at[j] = countBelow(a, n, leaving[j]) + equal;
      }
      std::size_t write = at[0];
      for (std::size_t j = 0; j < n_out; ++j) {
        const std::size_t from = at[j] + 1, to = j + 1 < n_out ? at[j + 1] : n;
        std::copy(a + from, a + to, a + write);
        write += to - from;
      }
      n = write;
    }
    if (n_in > 0) {
      float* out = next_.data();
      std::size_t k = 0, previous = 0;
      for (std::size_t j = 0; j < n_in; ++j) {
        const std::size_t at = countBelow(a, n, entering[j]);
        std::copy(a + previous, a + at, out + k);
        k += at - previous;
        out[k++] = entering[j];
        previous = at;
      }
      std::copy(a + previous, a + n, out + k);
      k += n - previous;
      sorted_.swap(next_);
      n = k;
    }
    n_ = n;
  }

  const DepthImage& depth_;
  const InstanceMask& mask_;
  int r_;
  std::size_t side_, window_;
  int u_ = -1, v_ = -1;
  std::uint32_t id_ = 0;
  std::vector<float> sorted_, next_;  // the window's values, sorted: the first n_
  std::size_t n_ = 0;
  std::vector<float> columns_;  // ring of sorted columns, side_ floats per slot
  std::vector<std::size_t> at_ = std::vector<std::size_t>(side_);  // where the leaving values sit
  std::vector<std::size_t> column_size_;
  std::vector<int> column_x_ = std::vector<int>(column_size_.size(), -1);
};

std::string objectName(const SceneDescription& scene, std::uint32_t id) {
  if (const SceneObject* o = scene.findObject(id); o && !o->name.empty()) return o->name;
  return "obj_" + std::to_string(id);
}

}  // namespace

LiftedView liftView(const SceneCamera& camera, const View& view, const PipelineOptions& options) {
  LiftedView out;
  out.camera_index = view.camera_index;
  const DepthImage& depth = view.depth;
  const InstanceMask& mask = view.mask;
  const cv::Mat band = options.erode_px > 0 ? edgeBand(mask, options.erode_px) : cv::Mat();
  const Eigen::Isometry3d& T_base_camera = camera.model.T_base_camera;
  const bool distorted = camera.model.hasDistortion();
  const double fx = camera.model.fx(), fy = camera.model.fy();
  const double cx = camera.model.cx(), cy = camera.model.cy();
  const double skew = camera.model.K(0, 1);
  const std::size_t width = static_cast<std::size_t>(std::max(0, depth.width));

  // the ids of the mask (sorted, without 0) and their pixel counts; ids come in runs along a
  // row, so a pixel's slot is looked up only when its id differs from the previous pixel's
  std::vector<std::uint32_t>& ids = out.ids;
  std::vector<std::size_t>& pixels = out.mask_pixels;
  std::uint32_t last_id = 0;
  std::int32_t last_slot = -1;
  for (const std::uint32_t id : mask.ids) {
    if (id == 0) continue;
    if (id != last_id) {
      auto it = std::lower_bound(ids.begin(), ids.end(), id);
      if (it == ids.end() || *it != id) {
        pixels.insert(pixels.begin() + (it - ids.begin()), 0);
        it = ids.insert(it, id);
      }
      last_id = id;
      last_slot = static_cast<std::int32_t>(it - ids.begin());
    }
    ++pixels[static_cast<std::size_t>(last_slot)];
  }
  const auto slotOf = [&](std::uint32_t id) {
    if (id == 0) return std::int32_t{-1};
    if (id != last_id) {
      last_id = id;
      last_slot = static_cast<std::int32_t>(std::lower_bound(ids.begin(), ids.end(), id) - ids.begin());
    }
    return last_slot;
  };

  // which pixels survive, and their (median-filtered) depth; lifted afterwards into matrices
  // allocated once at their final size
  struct Accepted {
    std::uint32_t pixel;
    float z;
  };
  std::vector<std::vector<Accepted>> accepted(ids.size());
  for (std::size_t k = 0; k < ids.size(); ++k) accepted[k].reserve(pixels[k]);
  std::vector<Accepted> background;
  const int stride = std::max(1, options.background_stride_px);
  background.reserve((width / static_cast<std::size_t>(stride) + 1) *
                     (static_cast<std::size_t>(std::max(0, depth.height)) / static_cast<std::size_t>(stride) + 1));
  WindowMedian median(depth, mask, std::max(0, options.depth_median_px));
  for (int v = 0; v < depth.height; ++v) {
    const bool background_row = v % stride == 0;
    const std::size_t row = static_cast<std::size_t>(v) * width;
    for (int u = 0; u < depth.width; ++u) {
      const std::size_t i = row + static_cast<std::size_t>(u);
      const std::int32_t slot = slotOf(mask.ids[i]);
      // background pixels are only needed sparsely, for the table plane
      if (slot < 0 && (!background_row || u % stride != 0)) continue;
      float z = depth.depth_m[i];
      if (!(z > 0)) continue;
      if (z < options.depth_min_m || z > options.depth_max_m) {
        ++out.rejected_range;
        continue;
      }
      if (!band.empty() && band.at<std::uint8_t>(v, u)) {
        if (slot >= 0) ++out.rejected_edge;
        continue;
      }
      if (isFlying(depth, u, v, z, options)) {
        if (slot >= 0) ++out.rejected_flying;
        continue;
      }
      if (slot < 0) {
        background.push_back({static_cast<std::uint32_t>(i), z});
        continue;
      }
      if (options.depth_median_px > 0) z = median(u, v);
      accepted[static_cast<std::size_t>(slot)].push_back({static_cast<std::uint32_t>(i), z});
    }
  }

  // lift: pinhole (with skew) in closed form, through the camera model when it is distorted
  const auto lift = [&](const std::vector<Accepted>& from, Eigen::Matrix3Xd* to) {
    to->resize(3, static_cast<Eigen::Index>(from.size()));
    for (std::size_t k = 0; k < from.size(); ++k) {
      const int u = static_cast<int>(from[k].pixel % width), v = static_cast<int>(from[k].pixel / width);
      const double z = from[k].z;
      Eigen::Vector3d p_camera;
      if (distorted) {
        p_camera = camera.model.unproject(Eigen::Vector2d(u, v), z);
      } else {
        const double y = (v - cy) / fy;
        p_camera = Eigen::Vector3d(((u - cx) - skew * y) / fx * z, y * z, z);
      }
      to->col(static_cast<Eigen::Index>(k)) = T_base_camera * p_camera;
    }
  };
  out.points.resize(ids.size());  // every id of the mask, even with no valid depth
  for (std::size_t k = 0; k < ids.size(); ++k) lift(accepted[k], &out.points[k]);
  lift(background, &out.background);
  return out;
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

Result<BoxFit> fitObjectBox(const ObjectCloud& cloud, const std::optional<constraints::Plane>& table,
                            const PipelineOptions& options, bool support_occluded) {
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
        const double h = table->normal.dot(pts.col(i)) - table->offset_m;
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
  b.size_m.array() += 2 * cloud.margin_m;
  fit.completed = complete;
  fit.box = b;
  return fit;
}

Result<SceneResult> runScenePipeline(const SceneDescription& scene, const std::vector<View>& views,
                                     const PipelineOptions& options) {
  if (views.empty()) return Diagnostics{{scene.root_dir, 0, 0, "frames", "the scene has no views"}};
  SceneResult result;

  // lift
  auto t0 = Clock::now();
  std::vector<LiftedView> lifted;
  lifted.reserve(views.size());
  for (const auto& view : views) {
    if (view.camera_index >= scene.cameras.size())
      return Diagnostics{{scene.root_dir, 0, 0, "cameras", "a view refers to camera " +
                                                             std::to_string(view.camera_index) + " of " +
                                                             std::to_string(scene.cameras.size())}};
    lifted.push_back(liftView(scene.cameras[view.camera_index], view, options));
  }
  result.times.lift_ms = msSince(t0);

  // fuse
  t0 = Clock::now();
  result.clouds = fuseObjects(scene, lifted);
  result.times.fuse_ms = msSince(t0);

  // clean
  t0 = Clock::now();
  for (auto& cloud : result.clouds) cleanCloud(&cloud, options);
  result.times.clean_ms = msSince(t0);

  // table plane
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

  // boxes
  t0 = Clock::now();
  for (const auto& cloud : result.clouds) {
    if (cloud.role != ObjectRole::kObstacle) continue;
    if (static_cast<std::size_t>(cloud.points_base.cols()) < options.min_points) {
      std::ostringstream w;
      w << "object " << cloud.name << " (id " << cloud.id << ") skipped: " << cloud.points_base.cols()
        << " points after cleaning (" << cloud.raw_points << " lifted from " << cloud.mask_pixels
        << " mask pixels), fewer than " << options.min_points;
      result.warnings.push_back(w.str());
      continue;
    }
    bool occluded = false;
    if (result.table && options.support_completion) {
      const double lowest =
          (result.table->normal.transpose() * cloud.points_base).minCoeff() - result.table->offset_m;
      if (lowest > options.support_gap_m)
        occluded = freeSpaceBelow(cloud, *result.table, scene, views) < options.free_space_fraction;
    }
    auto fit = fitObjectBox(cloud, result.table, options, occluded);
    if (!fit) {
      result.warnings.push_back(fit.errors().front().message);
      continue;
    }
    result.fits.push_back(*fit);
  }
  result.times.boxes_ms = msSince(t0);

  // mask ids the scene does not declare are obstacles (formats.md), but when the scene declares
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
