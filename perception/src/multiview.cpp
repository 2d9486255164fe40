#include "tangent/perception/multiview.hpp"

#include "tangent/core/parallel_for.hpp"

#include "detail/clusters.hpp"
#include "detail/radix_sort.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

namespace tangent::perception {
namespace {

// A view's camera as the per-point tests need it: base -> camera, the pinhole in closed form, and
// for a distorted camera the model plus the undistorted extent of its image (a plumb-bob
// polynomial folds back far off axis, so a point outside that extent is outside the image even
// when its distorted pixel lands inside).
struct Projector {
  const calib::CameraModel* model = nullptr;
  Eigen::Matrix3d R_camera_base;
  Eigen::Vector3d t_camera_base;
  double fx = 1, fy = 1, cx = 0, cy = 0, skew = 0;
  bool distorted = false;
  double x_lo = 0, x_hi = 0, y_lo = 0, y_hi = 0;  // undistorted x/z, y/z of the image (distorted only)
  int width = 0, height = 0;

  explicit Projector(const calib::CameraModel& m) : model(&m) {
    const Eigen::Isometry3d T_camera_base = m.T_base_camera.inverse();
    R_camera_base = T_camera_base.linear();
    t_camera_base = T_camera_base.translation();
    fx = m.fx();
    fy = m.fy();
    cx = m.cx();
    cy = m.cy();
    skew = m.K(0, 1);
    distorted = m.hasDistortion();
    width = m.width;
    height = m.height;
    if (distorted) {
      x_lo = y_lo = std::numeric_limits<double>::infinity();
      x_hi = y_hi = -x_lo;
      // the border of the image, every 16 pixels
      const auto extend = [&](double u, double v) {
        const Eigen::Vector2d n = m.undistortNormalized(Eigen::Vector2d(u, v));
        if (!n.allFinite()) return;
        x_lo = std::min(x_lo, n.x());
        x_hi = std::max(x_hi, n.x());
        y_lo = std::min(y_lo, n.y());
        y_hi = std::max(y_hi, n.y());
      };
      for (int u = 0; u <= width; u += 16) {
        extend(u, 0);
        extend(u, height - 1);
      }
      for (int v = 0; v <= height; v += 16) {
        extend(0, v);
        extend(width - 1, v);
      }
      // a fisheye past 90 degrees has no finite extent: no bound then
      if (!(x_lo < x_hi)) x_lo = y_lo = -1e9, x_hi = y_hi = 1e9;
      const double pad_x = 0.05 * (x_hi - x_lo), pad_y = 0.05 * (y_hi - y_lo);
      x_lo -= pad_x;
      x_hi += pad_x;
      y_lo -= pad_y;
      y_hi += pad_y;
    }
  }

  Eigen::Vector3d toCamera(const Eigen::Vector3d& p_base) const { return R_camera_base * p_base + t_camera_base; }

  // the pixel (rounded) and depth of a base-frame point; false behind the camera or with no pixel
  bool pixel(const Eigen::Vector3d& p_base, double* u, double* v, double* z) const {
    const Eigen::Vector3d p = toCamera(p_base);
    if (!(p.z() > 1e-6)) return false;
    const double x = p.x() / p.z(), y = p.y() / p.z();
    if (!distorted) {
      *u = fx * x + skew * y + cx;
      *v = fy * y + cy;
    } else {
      if (x < x_lo || x > x_hi || y < y_lo || y > y_hi) return false;
      const auto px = model->project(p);
      if (!px || !px->allFinite()) return false;
      *u = px->x();
      *v = px->y();
    }
    *z = p.z();
    return std::isfinite(*u) && std::isfinite(*v);
  }
};

struct ViewContext {
  const View* view = nullptr;
  Projector projector;
  // per pixel, for the hull: the object is in front of this depth (a surface seen through it);
  // empty when not computed
  std::vector<float> far_limit;
  bool mask_touches_border = false;
  bool holds_object = false;
  // the object's mask rectangle in undistorted coordinates (x/z, y/z), padded: the viewing cone
  // lies inside the four planes through the camera centre and its sides (hull only; only where
  // no other object beside the mask may hide part of it)
  bool has_frustum = false;
  double fx_lo = 0, fx_hi = 0, fy_lo = 0, fy_hi = 0;
};

bool maskHas(const InstanceMask& mask, int u, int v, int radius, std::uint32_t id) {
  const int u0 = std::max(0, u - radius), u1 = std::min(mask.width - 1, u + radius);
  const int v0 = std::max(0, v - radius), v1 = std::min(mask.height - 1, v + radius);
  for (int y = v0; y <= v1; ++y) {
    const std::uint32_t* row = mask.ids.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(mask.width);
    for (int x = u0; x <= u1; ++x)
      if (row[x] == id) return true;
  }
  return false;
}

// The verdict with an explicit mask tolerance. In hull mode (`cone`), a view whose mask holds the
// object bounds it by its viewing cone: behind the camera or outside the image is outside the
// cone (unless the mask touches the image border: the object may go on beyond it), and a point
// behind a surface seen through the object (far_limit) is not the object's.
ViewVerdict verdict(const ViewContext& c, std::uint32_t id, const Eigen::Vector3d& p_base, int mask_px,
                    const PipelineOptions& o, bool cone) {
  const bool bounds = cone && c.holds_object;
  double uf = 0, vf = 0, z = 0;
  if (!c.projector.pixel(p_base, &uf, &vf, &z))
    return bounds && !c.mask_touches_border ? ViewVerdict::kContradicted : ViewVerdict::kNoInformation;
  const int u = static_cast<int>(std::lround(uf)), v = static_cast<int>(std::lround(vf));
  const View& view = *c.view;
  if (u < 0 || v < 0 || u >= view.mask.width || v >= view.mask.height)
    return bounds && !c.mask_touches_border ? ViewVerdict::kContradicted : ViewVerdict::kNoInformation;
  const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(view.mask.width) + static_cast<std::size_t>(u);
  if (view.mask.ids[i] == id) {
    if (cone && !c.far_limit.empty() && z > c.far_limit[i]) return ViewVerdict::kContradicted;
    return ViewVerdict::kInMask;
  }
  const float d = view.depth.depth_m[i];
  const double band = o.consistency_depth_abs_m + o.consistency_depth_rel * z;
  if (d > 0 && d < z - band) return ViewVerdict::kOccluded;
  if (maskHas(view.mask, u, v, mask_px, id)) return ViewVerdict::kInMask;
  if (!(d > 0)) return bounds ? ViewVerdict::kContradicted : ViewVerdict::kNoInformation;
  return ViewVerdict::kContradicted;
}

std::vector<ViewContext> contexts(const SceneDescription& scene, const std::vector<View>& views) {
  std::vector<ViewContext> out;
  out.reserve(views.size());
  for (const auto& view : views) out.push_back({&view, Projector(scene.cameras[view.camera_index].model), {}, false, false});
  return out;
}

// The kept columns of *m (and entries of *weights, when it has one per column), in order.
std::size_t compactColumns(Eigen::Matrix3Xd* m, const std::vector<char>& keep, std::vector<float>* weights = nullptr) {
  if (weights && weights->size() != static_cast<std::size_t>(m->cols())) weights = nullptr;
  Eigen::Index kept = 0;
  for (Eigen::Index c = 0; c < m->cols(); ++c) {
    if (!keep[static_cast<std::size_t>(c)]) continue;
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

// The ray of pixel (u, v) in the base frame: origin and a direction with unit depth (t = depth).
bool pixelRay(const calib::CameraModel& camera, double u, double v, Eigen::Vector3d* origin, Eigen::Vector3d* dir) {
  const Eigen::Vector2d n = camera.undistortNormalized(Eigen::Vector2d(u, v));
  if (!n.allFinite()) return false;
  *origin = camera.T_base_camera.translation();
  *dir = camera.T_base_camera.linear() * Eigen::Vector3d(n.x(), n.y(), 1.0);
  return true;
}

// Clips the ray o + t d (t in [*t0, *t1]) to the axis-aligned box [lo, hi].
void clipToSlabs(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                 double* t0, double* t1) {
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < lo[a] || o[a] > hi[a]) *t1 = -1;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    *t0 = std::max(*t0, ta);
    *t1 = std::min(*t1, tb);
  }
}

void clipToWorkspace(const constraints::Workspace& w, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t0,
                     double* t1) {
  clipToSlabs(w.min_m, w.max_m, o, d, t0, t1);
}

// The same for an oriented box, in the box's frame.
void clipToBox(const OrientedBox& box, const Eigen::Vector3d& o, const Eigen::Vector3d& d, double* t0, double* t1) {
  const Eigen::Matrix3d Rt = box.R_base_box.transpose();
  clipToSlabs(-0.5 * box.size_m, 0.5 * box.size_m, Rt * (o - box.center_base), Rt * d, t0, t1);
}

// Squared distance from p (box frame) to the box of half sizes h.
double boxDistance2(const Eigen::Vector3d& local, const Eigen::Vector3d& h) {
  return (local.cwiseAbs() - h).cwiseMax(0.0).squaredNorm();
}


// The bounding rectangle and pixel count of one id in a mask.
struct MaskBounds {
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;
  std::size_t pixels = 0;
  bool touches_border = false;
};

// The id's rectangle from a maskRegions table of the mask; without one, the mask is scanned
MaskBounds boundsOf(const InstanceMask& m, std::uint32_t id, const std::vector<MaskRegion>* regions) {
  std::vector<MaskRegion> scanned;
  if (!regions) {
    scanned = maskRegions(m);
    regions = &scanned;
  }
  MaskBounds b;
  b.u0 = m.width;
  b.v0 = m.height;
  const auto it = std::lower_bound(regions->begin(), regions->end(), id,
                                   [](const MaskRegion& r, std::uint32_t key) { return r.id < key; });
  if (it == regions->end() || it->id != id || it->pixels == 0) return b;
  b.u0 = it->u0, b.v0 = it->v0, b.u1 = it->u1, b.v1 = it->v1;
  b.pixels = it->pixels;
  b.touches_border = b.u0 == 0 || b.v0 == 0 || b.u1 == m.width - 1 || b.v1 == m.height - 1;
  return b;
}

// Whether a pixel of another object lies within `radius` of the object's mask: it may hide part of
// the object, so the mask's rectangle does not bound the object there.
bool besideOtherObject(const InstanceMask& m, std::uint32_t id, const MaskBounds& b, int radius) {
  for (int v = std::max(0, b.v0 - radius); v <= std::min(m.height - 1, b.v1 + radius); ++v)
    for (int u = std::max(0, b.u0 - radius); u <= std::min(m.width - 1, b.u1 + radius); ++u) {
      const std::uint32_t other = m.at(u, v);
      if (other == 0 || other == id) continue;
      if (maskHas(m, u, v, radius, id)) return true;
    }
  return false;
}

}  // namespace

namespace {

// maskRegions, and with `depth` the valid depths in [lo, hi] (floats) of each id
std::vector<MaskRegion> scanMask(const InstanceMask& m, const float* depth, float lo, float hi) {
  std::vector<MaskRegion> out;
  const std::size_t w = static_cast<std::size_t>(std::max(0, m.width));
  if (w == 0) return out;
  MaskRegion* last = nullptr;
  for (int v = 0; v < m.height; ++v) {
    const std::size_t row_start = static_cast<std::size_t>(v) * w;
    const std::uint32_t* row = m.ids.data() + row_start;
    for (std::size_t u = 0; u < w;) {
      const std::uint32_t id = row[u];
      std::size_t end = u + 1;
      while (end < w && row[end] == id) ++end;
      if (id != 0) {
        // ids come in runs along a row, so the table is searched only when the id changes
        if (!last || last->id != id) {
          auto it = std::lower_bound(out.begin(), out.end(), id, [](const MaskRegion& r, std::uint32_t key) { return r.id < key; });
          if (it == out.end() || it->id != id) {
            MaskRegion r;
            r.id = id;
            r.u0 = m.width;
            r.v0 = m.height;
            it = out.insert(it, r);
          }
          last = &*it;
        }
        last->u0 = std::min(last->u0, static_cast<int>(u));
        last->u1 = std::max(last->u1, static_cast<int>(end) - 1);
        last->v0 = std::min(last->v0, v);
        last->v1 = v;
        last->pixels += end - u;
        if (depth) {
          const float* z = depth + row_start;
          std::size_t valid = 0;
          for (std::size_t j = u; j < end; ++j) valid += (z[j] > 0) & (z[j] >= lo) & (z[j] <= hi);
          last->valid_pixels += valid;
        }
      }
      u = end;
    }
  }
  return out;
}

}  // namespace

std::vector<MaskRegion> maskRegions(const InstanceMask& m) { return scanMask(m, nullptr, 0, 0); }

std::vector<MaskRegion> regionsWithDepths(const View& view, const PipelineOptions& options) {
  // z >= depth_min_m holds for a float z exactly when z >= lo, the least float not below it (and
  // z <= depth_max_m when z <= hi): float comparisons, which the compiler vectorises
  float lo = static_cast<float>(options.depth_min_m), hi = static_cast<float>(options.depth_max_m);
  if (static_cast<double>(lo) < options.depth_min_m) lo = std::nextafter(lo, std::numeric_limits<float>::infinity());
  if (static_cast<double>(hi) > options.depth_max_m) hi = std::nextafter(hi, -std::numeric_limits<float>::infinity());
  const bool sized = view.depth.depth_m.size() == view.mask.ids.size() && view.depth.width == view.mask.width;
  // a depth image of another size (a view the pipeline refuses): no depth to count
  return scanMask(view.mask, sized ? view.depth.depth_m.data() : nullptr, lo, hi);
}

namespace internal {

std::vector<std::uint32_t> clusterLabels(const Eigen::Ref<const Eigen::Matrix3Xd>& pts, double cell_m) {
  using internal::bitWidth;
  const Eigen::Index n = pts.cols();
  if (n == 0) return {};
  const double inv = 1.0 / cell_m;
  // cell coordinates from 1 (so that x - 1 is a valid coordinate) around the cloud's minimum,
  // clamped before the conversion to integers: at most 2^20 cells per axis (20 km of 2 cm cells),
  // past which points share the last cell
  constexpr double kMaxCell = static_cast<double>(1 << 20);
  const Eigen::Vector3d lo = pts.rowwise().minCoeff();
  std::array<std::uint64_t, 3> span{0, 0, 0};
  std::vector<std::array<std::uint32_t, 3>> cell(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector3d c = ((pts.col(i) - lo) * inv).array().floor().max(0.0).min(kMaxCell) + 1.0;
    auto& xyz = cell[static_cast<std::size_t>(i)];
    for (int a = 0; a < 3; ++a) {
      xyz[static_cast<std::size_t>(a)] = static_cast<std::uint32_t>(c[a]);
      span[static_cast<std::size_t>(a)] = std::max<std::uint64_t>(span[static_cast<std::size_t>(a)], xyz[static_cast<std::size_t>(a)]);
    }
  }
  // room for coordinate + 1 on every axis: at most 21 bits each
  const int by = bitWidth(span[1] + 1), bz = bitWidth(span[2] + 1);
  const int bits = bitWidth(span[0] + 1) + by + bz;
  const auto key = [&](std::uint64_t x, std::uint64_t y, std::uint64_t z) { return (((x << by) | y) << bz) | z; };
  std::vector<std::uint64_t> keys(static_cast<std::size_t>(n));
  std::vector<std::uint32_t> order(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < keys.size(); ++i) {
    keys[i] = key(cell[i][0], cell[i][1], cell[i][2]);
    order[i] = static_cast<std::uint32_t>(i);
  }
  internal::radixSortByKey(&keys, &order, bits);
  // the occupied cells, in key order; point_cell[point] = its cell's rank
  std::vector<std::uint64_t> cells;
  std::vector<std::uint32_t> point_cell(static_cast<std::size_t>(n));
  for (std::size_t j = 0; j < keys.size(); ++j) {
    if (j == 0 || keys[j] != keys[j - 1]) cells.push_back(keys[j]);
    point_cell[order[j]] = static_cast<std::uint32_t>(cells.size() - 1);
  }
  std::vector<std::uint32_t> parent(cells.size());
  std::iota(parent.begin(), parent.end(), 0u);
  const auto find = [&](std::uint32_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  // forward neighbours: (x, y, z + 1), and z - 1 .. z + 1 in columns (x, y + 1), (x + 1, y - 1),
  // (x + 1, y), (x + 1, y + 1); the offsets are added to the key, which stays in range because
  // coordinates are >= 1 and have a spare bit each
  const std::uint64_t ox = std::uint64_t{1} << (by + bz), oy = std::uint64_t{1} << bz;
  struct Column {
    std::uint64_t first, last;  // key offsets of the column's lowest and highest neighbour
    std::size_t cursor = 0;
  };
  std::array<Column, 5> columns{{{1, 1},
                                 {oy - 1, oy + 1},
                                 {ox - oy - 1, ox - oy + 1},
                                 {ox - 1, ox + 1},
                                 {ox + oy - 1, ox + oy + 1}}};
  for (std::size_t c = 0; c < cells.size(); ++c) {
    for (Column& col : columns) {
      const std::uint64_t first = cells[c] + col.first, last = cells[c] + col.last;
      while (col.cursor < cells.size() && cells[col.cursor] < first) ++col.cursor;
      for (std::size_t k = col.cursor; k < cells.size() && cells[k] <= last; ++k) {
        const std::uint32_t a = find(static_cast<std::uint32_t>(c)), b = find(static_cast<std::uint32_t>(k));
        if (a != b) parent[std::max(a, b)] = std::min(a, b);
      }
    }
  }
  // components numbered densely, in the order of their lowest cell (each root is its lowest cell)
  std::vector<std::uint32_t> component(cells.size());
  std::uint32_t components = 0;
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const std::uint32_t root = find(static_cast<std::uint32_t>(c));
    component[c] = root == c ? components++ : component[root];
  }
  std::vector<std::uint32_t> label(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < label.size(); ++i) label[i] = component[point_cell[i]];
  return label;
}

}  // namespace internal

const char* toString(ViewVerdict verdict) {
  switch (verdict) {
    case ViewVerdict::kNoInformation: return "no_information";
    case ViewVerdict::kInMask: return "in_mask";
    case ViewVerdict::kOccluded: return "occluded";
    case ViewVerdict::kContradicted: return "contradicted";
  }
  return "no_information";
}

ViewVerdict viewVerdict(const calib::CameraModel& camera, const View& view, std::uint32_t id,
                        const Eigen::Vector3d& p_base, const PipelineOptions& options) {
  const ViewContext c{&view, Projector(camera), {}, false, false};
  return verdict(c, id, p_base, std::max(0, options.consistency_mask_px), options, false);
}

std::vector<ConsistencyRejections> enforceConsistency(const SceneDescription& scene, const std::vector<View>& views,
                                                      std::vector<LiftedView>* lifted, const PipelineOptions& options) {
  const std::vector<ViewContext> ctx = contexts(scene, views);
  const std::size_t n_cameras = scene.cameras.size();
  struct Task {
    std::size_t view, slot;
  };
  std::vector<Task> tasks;
  for (std::size_t i = 0; i < lifted->size(); ++i)
    for (std::size_t k = 0; k < (*lifted)[i].points.size(); ++k)
      if ((*lifted)[i].points[k].cols() > 0) tasks.push_back({i, k});
  // per task: rejections by camera
  std::vector<std::vector<std::size_t>> by_camera(tasks.size(), std::vector<std::size_t>(n_cameras, 0));
  const int mask_px = std::max(0, options.consistency_mask_px);
  parallelFor(tasks.size(), options.threads, [&](std::size_t t) {
    LiftedView& l = (*lifted)[tasks[t].view];
    const std::size_t own_camera = views[tasks[t].view].camera_index;
    const std::uint32_t id = l.ids[tasks[t].slot];
    Eigen::Matrix3Xd& points = l.points[tasks[t].slot];
    std::vector<char> keep(static_cast<std::size_t>(points.cols()), 1);
    bool any = false;
    for (Eigen::Index c = 0; c < points.cols(); ++c) {
      const Eigen::Vector3d p = points.col(c);
      for (std::size_t j = 0; j < ctx.size(); ++j) {
        if (views[j].camera_index == own_camera) continue;  // the same viewpoint says nothing new
        if (verdict(ctx[j], id, p, mask_px, options, false) != ViewVerdict::kContradicted) continue;
        ++by_camera[t][views[j].camera_index];
        keep[static_cast<std::size_t>(c)] = 0;
        any = true;
      }
    }
    if (any) compactColumns(&points, keep, tasks[t].slot < l.weights.size() ? &l.weights[tasks[t].slot] : nullptr);
  });
  std::map<std::tuple<std::uint32_t, std::size_t, std::size_t>, std::size_t> totals;
  for (std::size_t t = 0; t < tasks.size(); ++t) {
    const std::uint32_t id = (*lifted)[tasks[t].view].ids[tasks[t].slot];
    for (std::size_t b = 0; b < n_cameras; ++b)
      if (by_camera[t][b]) totals[{id, views[tasks[t].view].camera_index, b}] += by_camera[t][b];
  }
  std::vector<ConsistencyRejections> out;
  for (const auto& [key, n] : totals) out.push_back({std::get<0>(key), std::get<1>(key), std::get<2>(key), n});
  return out;
}

std::vector<std::pair<std::uint32_t, DepthShares>> mergeDepthShares(const ViewRegions& regions) {
  std::map<std::uint32_t, DepthShares> shares;
  for (const auto& view : regions)
    for (const MaskRegion& r : view) {
      DepthShares& total = shares[r.id];
      total.mask_pixels += r.pixels;
      total.valid_pixels += r.valid_pixels;
    }
  return {shares.begin(), shares.end()};
}

std::vector<std::pair<std::uint32_t, DepthShares>> countMaskDepths(const std::vector<View>& views,
                                                                   const PipelineOptions& options) {
  ViewRegions regions(views.size());
  parallelFor(views.size(), options.threads, [&](std::size_t v) { regions[v] = regionsWithDepths(views[v], options); });
  return mergeDepthShares(regions);
}

std::size_t keepNearestCluster(ObjectCloud* cloud, const calib::CameraModel& camera, const PipelineOptions& options) {
  Eigen::Matrix3Xd& pts = cloud->points_base;
  const Eigen::Index n = pts.cols();
  if (n == 0 || !(options.cluster_cell_m > 0)) return 0;
  const std::vector<std::uint32_t> label = internal::clusterLabels(pts, options.cluster_cell_m);
  const std::size_t clusters = *std::max_element(label.begin(), label.end()) + std::size_t{1};
  if (clusters <= 1) return 0;
  // per cluster: its points' depths in the camera, grouped by a counting sort on the label
  std::vector<std::size_t> start(clusters + 1, 0);
  for (const std::uint32_t l : label) ++start[l + 1];
  std::partial_sum(start.begin(), start.end(), start.begin());
  std::vector<double> depth(static_cast<std::size_t>(n));
  {
    std::vector<std::size_t> at(start.begin(), start.end() - 1);
    const Eigen::Isometry3d T_camera_base = camera.T_base_camera.inverse();
    for (Eigen::Index i = 0; i < n; ++i)
      depth[at[label[static_cast<std::size_t>(i)]]++] = (T_camera_base * Eigen::Vector3d(pts.col(i))).z();
  }
  std::uint32_t best = 0, largest = 0;
  double best_depth = std::numeric_limits<double>::infinity();
  std::size_t largest_size = 0;
  for (std::uint32_t c = 0; c < clusters; ++c) {
    const std::size_t size = start[c + 1] - start[c];
    if (size > largest_size) largest_size = size, largest = c;
    if (static_cast<double>(size) < options.cluster_min_share * static_cast<double>(n)) continue;
    const auto first = depth.begin() + static_cast<std::ptrdiff_t>(start[c]);
    const auto mid = first + static_cast<std::ptrdiff_t>(size / 2);
    std::nth_element(first, mid, depth.begin() + static_cast<std::ptrdiff_t>(start[c + 1]));
    if (*mid < best_depth) best_depth = *mid, best = c;
  }
  if (!std::isfinite(best_depth)) best = largest;
  std::vector<char> keep(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) keep[static_cast<std::size_t>(i)] = label[static_cast<std::size_t>(i)] == best;
  return compactColumns(&pts, keep, &cloud->weights);
}

Result<HullResult> visualHull(const SceneDescription& scene, const std::vector<View>& views, std::uint32_t id,
                              const std::optional<constraints::Plane>& table,
                              const std::optional<constraints::Workspace>& workspace, const PipelineOptions& options,
                              const ViewRegions* regions, const OrientedBox* within) {
  std::vector<ViewContext> ctx = contexts(scene, views);
  const PipelineOptions& o = options;
  // which views hold the object, how much of it, and whether its mask reaches the image border
  std::size_t primary = views.size(), primary_pixels = 0;
  std::vector<std::size_t> cameras;
  for (std::size_t j = 0; j < views.size(); ++j) {
    const MaskBounds bounds = boundsOf(views[j].mask, id, regions && j < regions->size() ? &(*regions)[j] : nullptr);
    const std::size_t count = bounds.pixels;
    const bool border = bounds.touches_border;
    ctx[j].holds_object = count > 0;
    ctx[j].mask_touches_border = border;
    if (count > 0 && !border && !besideOtherObject(views[j].mask, id, bounds, 3)) {
      // the rectangle's border every few pixels, undistorted, padded by the cone tolerance
      const calib::CameraModel& camera = scene.cameras[views[j].camera_index].model;
      const double pad = o.hull_mask_px + 2.0;
      const double u0 = bounds.u0 - pad, u1 = bounds.u1 + pad, v0 = bounds.v0 - pad, v1 = bounds.v1 + pad;
      ViewContext& c = ctx[j];
      c.fx_lo = c.fy_lo = std::numeric_limits<double>::infinity();
      c.fx_hi = c.fy_hi = -c.fx_lo;
      bool finite = true;
      const auto extend = [&](double u, double v) {
        const Eigen::Vector2d n = camera.undistortNormalized(Eigen::Vector2d(u, v));
        if (!n.allFinite()) {
          finite = false;
          return;
        }
        c.fx_lo = std::min(c.fx_lo, n.x());
        c.fx_hi = std::max(c.fx_hi, n.x());
        c.fy_lo = std::min(c.fy_lo, n.y());
        c.fy_hi = std::max(c.fy_hi, n.y());
      };
      const int n_u = std::max(2, static_cast<int>((u1 - u0) / 8)), n_v = std::max(2, static_cast<int>((v1 - v0) / 8));
      for (int k = 0; k <= n_u; ++k) {
        extend(u0 + (u1 - u0) * k / n_u, v0);
        extend(u0 + (u1 - u0) * k / n_u, v1);
      }
      for (int k = 0; k <= n_v; ++k) {
        extend(u0, v0 + (v1 - v0) * k / n_v);
        extend(u1, v0 + (v1 - v0) * k / n_v);
      }
      // a distorted edge bows between the samples: pad by a further 2% of the extent
      const double px = 0.02 * (c.fx_hi - c.fx_lo), py = 0.02 * (c.fy_hi - c.fy_lo);
      c.fx_lo -= px, c.fx_hi += px, c.fy_lo -= py, c.fy_hi += py;
      c.has_frustum = finite;
    }
    if (count > 0 && std::find(cameras.begin(), cameras.end(), views[j].camera_index) == cameras.end())
      cameras.push_back(views[j].camera_index);
    if (count > primary_pixels) primary = j, primary_pixels = count;
  }
  if (primary == views.size())
    return Diagnostics{{scene.root_dir, 0, 0, "objects", "id " + std::to_string(id) + " is in no mask"}};

  // far limits: a depth measured inside the object's mask that another camera contradicts is a
  // surface seen through the object, so the object is in front of it
  const int mask_px = std::max(0, o.consistency_mask_px);
  parallelFor(views.size(), o.threads, [&](std::size_t j) {
    if (!ctx[j].holds_object) return;
    const View& view = views[j];
    const calib::CameraModel& camera = scene.cameras[view.camera_index].model;
    std::vector<float> far(view.mask.ids.size(), std::numeric_limits<float>::infinity());
    for (int v = 0; v < view.mask.height; ++v)
      for (int u = 0; u < view.mask.width; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * static_cast<std::size_t>(view.mask.width) + static_cast<std::size_t>(u);
        const float d = view.depth.depth_m[i];
        if (view.mask.ids[i] != id || !(d > 0)) continue;
        const Eigen::Vector3d p = camera.T_base_camera * camera.unproject(Eigen::Vector2d(u, v), d);
        if (!p.allFinite()) continue;
        for (std::size_t k = 0; k < views.size(); ++k) {
          if (views[k].camera_index == view.camera_index) continue;
          if (verdict(ctx[k], id, p, mask_px, o, false) == ViewVerdict::kContradicted) {
            far[i] = static_cast<float>(d + o.consistency_depth_abs_m + o.consistency_depth_rel * d);
            break;
          }
        }
      }
    ctx[j].far_limit = std::move(far);
  });

  // rays of the primary view's dilated mask
  const View& pv = views[primary];
  const calib::CameraModel& pcam = scene.cameras[pv.camera_index].model;
  cv::Mat in(pv.mask.height, pv.mask.width, CV_8U, cv::Scalar(0));
  for (int v = 0; v < pv.mask.height; ++v)
    for (int u = 0; u < pv.mask.width; ++u)
      if (pv.mask.at(u, v) == id) in.at<std::uint8_t>(v, u) = 1;
  cv::Mat dilated = in;
  if (o.hull_mask_px > 0)
    cv::dilate(in, dilated,
               cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * o.hull_mask_px + 1, 2 * o.hull_mask_px + 1)));
  struct Pixel {
    int u, v;
  };
  // Rays: every pixel of the dilated mask's border (its extremes) and every stride-th pixel
  // inside. Bounded work for any mask: at most kMaxRays of each (a mask over the whole image
  // would cast 200k), thinned evenly beyond that, and kMaxSteps samples per ray (a ray from
  // 0.1 m to 6 m at 4 mm has 1500), spread evenly beyond that. At the default stride the interior
  // thins for masks over about 32k pixels (a 20 cm object at 1 m for a 900 px focal length);
  // the border only past 8000 border pixels.
  constexpr std::size_t kMaxRays = 8000;
  constexpr double kMaxSteps = 512;
  std::vector<Pixel> border, interior;
  const int stride = std::max(1, o.hull_stride_px);
  for (int v = 0; v < dilated.rows; ++v)
    for (int u = 0; u < dilated.cols; ++u) {
      if (!dilated.at<std::uint8_t>(v, u)) continue;
      const bool edge = u == 0 || v == 0 || u == dilated.cols - 1 || v == dilated.rows - 1 ||
                        !dilated.at<std::uint8_t>(v, u - 1) || !dilated.at<std::uint8_t>(v, u + 1) ||
                        !dilated.at<std::uint8_t>(v - 1, u) || !dilated.at<std::uint8_t>(v + 1, u);
      if (edge) border.push_back({u, v});
      else if (u % stride == 0 && v % stride == 0) interior.push_back({u, v});
    }
  const auto thin = [&](std::vector<Pixel>* list) {
    if (list->size() <= kMaxRays) return;
    const std::size_t every = (list->size() + kMaxRays - 1) / kMaxRays;
    std::size_t n = 0;
    for (std::size_t r = 0; r < list->size(); r += every) (*list)[n++] = (*list)[r];
    list->resize(n);
  };
  thin(&border);
  thin(&interior);
  std::vector<Pixel> rays = std::move(border);
  rays.insert(rays.end(), interior.begin(), interior.end());
  const int hull_px = std::max(0, o.hull_mask_px);
  // per ray, its runs of consecutive samples inside the hull: only their ends are kept (a box
  // around the ends holds every sample between them), which bounds the memory and the box fit
  // by the rays, not by rays x samples
  struct Run {
    Eigen::Vector3d first, last;
    std::size_t samples = 0;
  };
  std::vector<std::vector<Run>> kept(rays.size());
  const bool other_views = std::any_of(views.begin(), views.end(),
                                       [&](const View& view) { return view.camera_index != pv.camera_index; });
  parallelFor((rays.size() + 63) / 64, o.threads, [&](std::size_t chunk) {
    for (std::size_t r = chunk * 64; r < std::min(rays.size(), chunk * 64 + 64); ++r) {
      Eigen::Vector3d origin, dir;
      if (!pixelRay(pcam, rays[r].u, rays[r].v, &origin, &dir)) continue;
      double t0 = o.depth_min_m, t1 = o.depth_max_m;
      if (table) {
        // down to the table, and support_depth_m into it as completed boxes (the plane's uncertainty)
        const double nd = table->normal.dot(dir),
                     h0 = table->normal.dot(origin) - table->offset_m + o.support_depth_m;
        if (nd < 0) t1 = std::min(t1, h0 / -nd);
        else if (h0 < 0) t1 = -1;  // below the table looking away from it
      }
      if (workspace) clipToWorkspace(*workspace, origin, dir, &t0, &t1);
      if (within) clipToBox(*within, origin, dir, &t0, &t1);
      const std::size_t pi =
          static_cast<std::size_t>(rays[r].v) * static_cast<std::size_t>(pv.mask.width) + static_cast<std::size_t>(rays[r].u);
      if (!ctx[primary].far_limit.empty()) t1 = std::min(t1, static_cast<double>(ctx[primary].far_limit[pi]));
      // only where the ray is inside every other view's mask rectangle can it be inside their cones
      for (std::size_t j = 0; j < views.size() && t1 >= t0; ++j) {
        const ViewContext& c = ctx[j];
        if (!c.has_frustum || views[j].camera_index == pv.camera_index) continue;
        const Eigen::Vector3d a = c.projector.toCamera(origin), b = c.projector.R_camera_base * dir;
        // each side: k0 + t k1 >= 0
        const auto side = [&](double k0, double k1) {
          if (std::abs(k1) < 1e-15) {
            if (k0 < 0) t1 = -1;
          } else if (k1 > 0) {
            t0 = std::max(t0, -k0 / k1);
          } else {
            t1 = std::min(t1, -k0 / k1);
          }
        };
        side(a.z() - 1e-6, b.z());
        side(a.x() - c.fx_lo * a.z(), b.x() - c.fx_lo * b.z());
        side(c.fx_hi * a.z() - a.x(), c.fx_hi * b.z() - b.x());
        side(a.y() - c.fy_lo * a.z(), b.y() - c.fy_lo * b.z());
        side(c.fy_hi * a.z() - a.y(), c.fy_hi * b.z() - b.y());
      }
      if (!(t1 >= t0)) continue;
      const double dt = std::max(o.hull_step_m / dir.norm(), (t1 - t0) / kMaxSteps);
      const int steps = static_cast<int>(std::ceil((t1 - t0) / dt));
      if (!other_views) {  // nothing else to test: the whole segment is inside
        kept[r].push_back({origin + t0 * dir, origin + t1 * dir, static_cast<std::size_t>(steps) + 1});
        continue;
      }
      bool open = false;
      for (int s = 0; s <= steps; ++s) {
        const double t = std::min(t1, t0 + s * dt);
        const Eigen::Vector3d p = origin + t * dir;
        bool inside = true;
        for (std::size_t j = 0; j < views.size() && inside; ++j) {
          if (views[j].camera_index == pv.camera_index) continue;
          inside = verdict(ctx[j], id, p, hull_px, o, true) != ViewVerdict::kContradicted;
        }
        if (inside && !open) kept[r].push_back({p, p, 0});
        if (inside) {
          kept[r].back().last = p;
          ++kept[r].back().samples;
        }
        open = inside;
      }
    }
  });
  // The object is one body: keep the largest connected part (by samples). Apart from it are
  // pockets that no other view can clear, such as the inside of an object seen through a
  // transparent one. Connectivity on points every cell_m at most along each run: consecutive
  // ones are then in the same or adjacent cells, so a run is one component. The cells are
  // 2.5 hull steps (1 cm), coarser only when the runs add up to more than kMaxPoints cells (a
  // single view of a mask far away casts rays metres long): bounded work, and pockets closer
  // to the body than a cell join it, which only makes the box larger.
  constexpr double kMaxPoints = 250000;
  double length_m = 0;
  for (const auto& k : kept)
    for (const Run& run : k) length_m += (run.last - run.first).norm();
  const double cell_m = std::max({0.01, 2.5 * o.hull_step_m, length_m / kMaxPoints});
  std::vector<const Run*> runs;
  std::vector<std::uint32_t> run_of_point;
  std::vector<Eigen::Vector3d> points;
  points.reserve(static_cast<std::size_t>(length_m / cell_m) + 2 * rays.size() + 16);
  run_of_point.reserve(points.capacity());
  for (const auto& k : kept)
    for (const Run& run : k) {
      const double length = (run.last - run.first).norm();
      const int pieces = std::max(1, static_cast<int>(std::ceil(length / cell_m)));
      for (int q = 0; q <= pieces; ++q) {
        points.push_back(run.first + (run.last - run.first) * (static_cast<double>(q) / pieces));
        run_of_point.push_back(static_cast<std::uint32_t>(runs.size()));
      }
      runs.push_back(&run);
    }
  if (runs.empty())
    return Diagnostics{{scene.root_dir, 0, 0, "objects",
                        "the visual hull of id " + std::to_string(id) + " is empty (the views' masks do not agree)"}};
  const Eigen::Map<const Eigen::Matrix3Xd> point_matrix(points.front().data(), 3, static_cast<Eigen::Index>(points.size()));
  const std::vector<std::uint32_t> label = internal::clusterLabels(point_matrix, cell_m);
  std::vector<std::uint32_t> run_label(runs.size());
  for (std::size_t i = 0; i < label.size(); ++i) run_label[run_of_point[i]] = label[i];
  std::vector<std::size_t> sizes(*std::max_element(label.begin(), label.end()) + std::size_t{1}, 0);
  for (std::size_t r = 0; r < runs.size(); ++r) sizes[run_label[r]] += runs[r]->samples;
  const auto largest = static_cast<std::uint32_t>(std::max_element(sizes.begin(), sizes.end()) - sizes.begin());
  HullResult out;
  out.constraining_cameras = cameras.size();
  std::size_t ends = 0;
  for (std::size_t r = 0; r < runs.size(); ++r)
    if (run_label[r] == largest) ends += runs[r]->samples > 1 ? 2 : 1;
  out.samples_base.resize(3, static_cast<Eigen::Index>(ends));
  Eigen::Index c = 0;
  for (std::size_t r = 0; r < runs.size(); ++r) {
    if (run_label[r] != largest) continue;
    out.samples_base.col(c++) = runs[r]->first;
    if (runs[r]->samples > 1) out.samples_base.col(c++) = runs[r]->last;
  }
  return out;
}

double coverSilhouettes(OrientedBox* box, const SceneDescription& scene, const std::vector<View>& views,
                        std::uint32_t id, const PipelineOptions& options, const ViewRegions* regions) {
  const Eigen::Vector3d size0 = box->size_m, center0 = box->center_base;
  Eigen::Vector3d lo = -box->size_m / 2, hi = box->size_m / 2;  // box frame, about center0
  const Eigen::Matrix3d R = box->R_base_box;
  for (std::size_t j = 0; j < views.size(); ++j) {
    const View& view = views[j];
    const InstanceMask& m = view.mask;
    // the object's pixels in their bounding rectangle
    const MaskBounds bounds = boundsOf(m, id, regions && j < regions->size() ? &(*regions)[j] : nullptr);
    if (bounds.pixels == 0) continue;
    const int u0 = bounds.u0, v0 = bounds.v0, u1 = bounds.u1, v1 = bounds.v1;
    cv::Mat in(v1 - v0 + 1, u1 - u0 + 1, CV_8U, cv::Scalar(0));
    for (int v = v0; v <= v1; ++v)
      for (int u = u0; u <= u1; ++u)
        if (m.at(u, v) == id) in.at<std::uint8_t>(v - v0, u - u0) = 1;
    cv::Mat labels, stats, centroids;
    const int n = cv::connectedComponentsWithStats(in, labels, stats, centroids, 8, CV_32S);
    std::vector<char> use(static_cast<std::size_t>(n), 0);
    int largest = 1;
    bool any = false;
    for (int k = 1; k < n; ++k) {
      const int area = stats.at<int>(k, cv::CC_STAT_AREA);
      if (area > stats.at<int>(largest, cv::CC_STAT_AREA)) largest = k;
      if (area >= options.silhouette_min_component_px) use[static_cast<std::size_t>(k)] = 1, any = true;
    }
    if (!any && n > 1) use[static_cast<std::size_t>(largest)] = 1;
    // border pixels of the used components, undistorted, then their convex hull: the box's
    // projection is convex in undistorted coordinates, so covering the hull's vertices covers all
    const calib::CameraModel& camera = scene.cameras[view.camera_index].model;
    std::vector<cv::Point2f> border;
    for (int y = 0; y < in.rows; ++y)
      for (int x = 0; x < in.cols; ++x) {
        const int l = labels.at<int>(y, x);
        if (l == 0 || !use[static_cast<std::size_t>(l)]) continue;
        const bool edge = x == 0 || y == 0 || x == in.cols - 1 || y == in.rows - 1 || !labels.at<int>(y, x - 1) ||
                          !labels.at<int>(y, x + 1) || !labels.at<int>(y - 1, x) || !labels.at<int>(y + 1, x);
        if (!edge) continue;
        // the pixel's corners: the box must cover the whole pixel, not only its centre (half a
        // pixel is 0.5 to 0.8 mm at a metre for 910 to 612 px focal lengths)
        const double r = 0.5 + std::max(0.0, options.silhouette_dilate_px);
        for (const double du : {-r, r})
          for (const double dv : {-r, r}) {
            const Eigen::Vector2d nrm = camera.undistortNormalized(Eigen::Vector2d(x + u0 + du, y + v0 + dv));
            if (nrm.allFinite()) border.emplace_back(static_cast<float>(nrm.x()), static_cast<float>(nrm.y()));
          }
      }
    if (border.empty()) continue;
    std::vector<cv::Point2f> hull;
    cv::convexHull(border, hull);
    const Eigen::Vector3d origin = R.transpose() * (camera.T_base_camera.translation() - center0);
    for (const auto& q : hull) {
      const Eigen::Vector3d dir = R.transpose() * (camera.T_base_camera.linear() * Eigen::Vector3d(q.x, q.y, 1.0));
      // the ray's nearest approach to the current box (centre (lo + hi) / 2, half sizes (hi - lo) / 2);
      // the squared distance is convex in t: golden-section search over the depth range
      const Eigen::Vector3d mid = (lo + hi) / 2, half = (hi - lo) / 2;
      const auto dist2 = [&](double t) { return boxDistance2(origin + t * dir - mid, half); };
      // at the depths the box occupies in this camera: a ray that passes beside the box grows it
      // sideways, not towards the camera or away from it, where the object is not
      const Eigen::Vector3d axis = R.transpose() * camera.T_base_camera.linear().col(2);  // optical axis, box frame
      double a = std::numeric_limits<double>::infinity(), b = -a;
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner(k & 1 ? hi.x() : lo.x(), k & 2 ? hi.y() : lo.y(), k & 4 ? hi.z() : lo.z());
        const double depth = axis.dot(corner - origin);
        a = std::min(a, depth);
        b = std::max(b, depth);
      }
      a = std::max(a, options.depth_min_m);
      if (!(b > a)) continue;  // the box is behind the camera
      const double g = (std::sqrt(5.0) - 1) / 2;
      double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = dist2(x1), f2 = dist2(x2);
      for (int it = 0; it < 80 && f1 > 0 && f2 > 0; ++it) {
        if (f1 < f2) {
          b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = dist2(x1);
        } else {
          a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = dist2(x2);
        }
      }
      if (f1 <= 0 || f2 <= 0) continue;  // the ray meets the box
      const Eigen::Vector3d p = origin + (f1 < f2 ? x1 : x2) * dir;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
  }
  box->center_base = center0 + R * ((lo + hi) / 2);
  box->size_m = hi - lo;
  const Eigen::Vector3d grow_lo = -size0 / 2 - lo, grow_hi = hi - size0 / 2;
  return std::max(grow_lo.maxCoeff(), grow_hi.maxCoeff());
}

}  // namespace tangent::perception
