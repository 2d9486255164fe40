// The multi-view stages on scenes ray-cast here: a table (z = 0) with one axis-aligned block,
// seen by cameras around it. The block's material decides what its mask pixels measure: its own
// surface (opaque), the table behind it (transparent) or nothing (dark).
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/extract_clusters.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <utility>
#include <vector>

#include "../common/look_at.hpp"
#include "detail/clusters.hpp"
#include "tangent/perception/multiview.hpp"

namespace tangent::perception {
namespace {

enum class Material { kOpaque, kTransparent, kDark, kSpecular };

struct Block {
  Eigen::Vector3d lo{-0.04, -0.03, 0.0}, hi{0.04, 0.03, 0.10};
  std::uint32_t id = 1;
  Material material = Material::kOpaque;
};

// a 400x300 view (f = 440) at `eye` looking at `target`, z up
SceneCamera lookAt(const std::string& name, const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  return testing::lookAt(name, eye, target, 400, 300, 440);
}

// ray-box slab test: the entry distance, or infinity
double hitBlock(const Block& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t0 = 0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(d[a]) < 1e-12) {
      if (o[a] < b.lo[a] || o[a] > b.hi[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
  }
  return t0 <= t1 ? t0 : std::numeric_limits<double>::infinity();
}

// depth along the optical axis and ids of every pixel (pixel centres)
View render(const SceneCamera& cam, std::size_t camera_index, const std::vector<Block>& blocks) {
  View v;
  v.camera_index = camera_index;
  v.depth.width = v.mask.width = cam.model.width;
  v.depth.height = v.mask.height = cam.model.height;
  v.depth.depth_m.assign(static_cast<std::size_t>(cam.model.width * cam.model.height), 0.0f);
  v.mask.ids.assign(v.depth.depth_m.size(), 0);
  const Eigen::Vector3d o = cam.model.T_base_camera.translation();
  for (int y = 0; y < cam.model.height; ++y)
    for (int x = 0; x < cam.model.width; ++x) {
      const Eigen::Vector3d n((x - cam.model.cx()) / cam.model.fx(), (y - cam.model.cy()) / cam.model.fy(), 1.0);
      const Eigen::Vector3d d = cam.model.T_base_camera.linear() * n;  // unit depth per t
      const double t_table = d.z() < 0 ? -o.z() / d.z() : std::numeric_limits<double>::infinity();
      double t_first = std::numeric_limits<double>::infinity(), t_solid = t_table;
      std::uint32_t id = 0;
      for (const auto& b : blocks) {
        const double t = hitBlock(b, o, d);
        if (t < t_first) t_first = t, id = b.id;
        if (b.material == Material::kOpaque && t < t_solid) t_solid = t;
      }
      const std::size_t i = static_cast<std::size_t>(y * cam.model.width + x);
      v.mask.ids[i] = t_first < t_table ? id : 0;
      const Block* first = nullptr;
      for (const auto& b : blocks)
        if (b.id == v.mask.ids[i]) first = &b;
      double depth = t_solid;
      if (first && first->material == Material::kDark) depth = 0;
      // a specular object: patches of 8 x 8 pixels, one in three, read a reflection 0.4 m behind it
      if (first && first->material == Material::kSpecular && (x / 8 + y / 8) % 3 == 0) depth = t_first + 0.4;
      v.depth.depth_m[i] = std::isfinite(depth) ? static_cast<float>(depth) : 0.0f;
    }
  return v;
}

struct Rig {
  SceneDescription scene;
  std::vector<View> views;
};

Rig rig(const std::vector<Block>& blocks, int cameras = 3) {
  Rig r;
  r.scene.root_dir = "/virtual";
  r.scene.frames = {"000000"};
  for (int k = 0; k < cameras; ++k) {
    const double a = 2 * M_PI * k / cameras + 0.3;
    r.scene.cameras.push_back(
        lookAt("cam" + std::to_string(k), Eigen::Vector3d(0.8 * std::cos(a), 0.8 * std::sin(a), 0.5), Eigen::Vector3d(0, 0, 0.05)));
    r.views.push_back(render(r.scene.cameras.back(), static_cast<std::size_t>(k), blocks));
  }
  return r;
}

PipelineOptions noiseless() {
  PipelineOptions o;
  o.depth_median_px = 0;
  o.threads = 1;
  return o;
}

TEST(Multiview, VerdictsOfAnotherView) {
  Block b;
  const Rig r = rig({b});
  const auto& cam1 = r.scene.cameras[1].model;
  const View& view1 = r.views[1];
  const PipelineOptions o = noiseless();
  // a point on the block's top face is in camera 1's mask
  EXPECT_EQ(viewVerdict(cam1, view1, 1, Eigen::Vector3d(0, 0, 0.10), o), ViewVerdict::kInMask);
  // a point on the table far from the block: camera 1 sees the table there, labelled background,
  // at the point's depth
  EXPECT_EQ(viewVerdict(cam1, view1, 1, Eigen::Vector3d(0.15, 0.1, 0.0), o), ViewVerdict::kContradicted);
  // a point hovering above the table: camera 1 sees the table behind it, free space
  EXPECT_EQ(viewVerdict(cam1, view1, 1, Eigen::Vector3d(0.15, 0.1, 0.05), o), ViewVerdict::kContradicted);
  // a point inside the block's body, but claimed by another id: the block occludes it in view 1
  EXPECT_EQ(viewVerdict(cam1, view1, 2, Eigen::Vector3d(0, 0, 0.05), o), ViewVerdict::kOccluded);
  // behind the camera, and outside its image
  const Eigen::Vector3d behind = cam1.T_base_camera * Eigen::Vector3d(0, 0, -0.5);
  EXPECT_EQ(viewVerdict(cam1, view1, 1, behind, o), ViewVerdict::kNoInformation);
  const Eigen::Vector3d aside = cam1.T_base_camera * Eigen::Vector3d(5, 0, 1);
  EXPECT_EQ(viewVerdict(cam1, view1, 1, aside, o), ViewVerdict::kNoInformation);
  // no depth at the pixel: no evidence
  View holes = view1;
  std::fill(holes.depth.depth_m.begin(), holes.depth.depth_m.end(), 0.0f);
  EXPECT_EQ(viewVerdict(cam1, holes, 1, Eigen::Vector3d(0.15, 0.1, 0.0), o), ViewVerdict::kNoInformation);
  // the table point of a background pixel next to the mask: in the mask within a 2-pixel
  // tolerance, contradicted without one
  int bu = -1, bv = -1;
  for (int y = 1; y + 1 < view1.mask.height && bu < 0; ++y)
    for (int x = 1; x + 1 < view1.mask.width; ++x)
      if (view1.mask.at(x, y) == 0 && view1.mask.at(x + 1, y) == 1 && view1.depth.at(x, y) > 0) {
        bu = x, bv = y;
        break;
      }
  ASSERT_GE(bu, 0);
  const Eigen::Vector3d table_point = cam1.T_base_camera * cam1.unproject(Eigen::Vector2d(bu, bv), view1.depth.at(bu, bv));
  PipelineOptions tolerance = o;
  tolerance.consistency_mask_px = 2;
  EXPECT_EQ(viewVerdict(cam1, view1, 1, table_point, tolerance), ViewVerdict::kInMask);
  tolerance.consistency_mask_px = 0;
  EXPECT_EQ(viewVerdict(cam1, view1, 1, table_point, tolerance), ViewVerdict::kContradicted);
}

Eigen::Index pointsOf(const LiftedView& l, std::uint32_t id) {
  for (std::size_t k = 0; k < l.ids.size(); ++k)
    if (l.ids[k] == id) return l.points[k].cols();
  return 0;
}

TEST(Multiview, ConsistencyKeepsAnOpaqueObjectAndDropsWhatIsSeenThroughATransparentOne) {
  Block opaque;
  Block glass;
  glass.id = 2;
  glass.material = Material::kTransparent;
  glass.lo = Eigen::Vector3d(-0.03, 0.12, 0.0);
  glass.hi = Eigen::Vector3d(0.03, 0.18, 0.12);
  const Rig r = rig({opaque, glass});
  PipelineOptions o = noiseless();
  std::vector<LiftedView> lifted;
  for (const auto& view : r.views) lifted.push_back(liftView(r.scene.cameras[view.camera_index], view, o));
  std::vector<Eigen::Index> opaque_before, glass_before;
  for (const auto& l : lifted) {
    opaque_before.push_back(pointsOf(l, 1));
    glass_before.push_back(pointsOf(l, 2));
  }
  const auto rejections = enforceConsistency(r.scene, r.views, &lifted, o);
  Eigen::Index glass_after = 0, glass_total = 0;
  for (std::size_t i = 0; i < lifted.size(); ++i) {
    // every opaque point is on the block, which every camera sees or is occluded by: none goes
    EXPECT_EQ(pointsOf(lifted[i], 1), opaque_before[i]) << "view " << i;
    glass_after += pointsOf(lifted[i], 2);
    glass_total += glass_before[i];
  }
  ASSERT_GT(glass_total, 300);
  // what the glass's masks measured is the table behind it: the other cameras see that table
  // as background (or see through it), except where it is behind the glass for them too
  EXPECT_LT(glass_after, glass_total / 3) << glass_after << " of " << glass_total;
  // what is kept is the table right behind the glass in the other views too (near its
  // footprint), or table no other camera sees (nothing can contradict it)
  std::size_t near = 0, unseen = 0;
  for (std::size_t i = 0; i < lifted.size(); ++i)
    for (std::size_t k = 0; k < lifted[i].ids.size(); ++k) {
      if (lifted[i].ids[k] != 2) continue;
      for (Eigen::Index c = 0; c < lifted[i].points[k].cols(); ++c) {
        const Eigen::Vector3d p = lifted[i].points[k].col(c);
        const Eigen::Vector3d out = (p - glass.hi).cwiseMax(glass.lo - p).cwiseMax(0.0);
        if (out.norm() < 0.03) {
          ++near;
          continue;
        }
        for (std::size_t j = 0; j < r.views.size(); ++j) {
          if (j == i) continue;
          const auto& cam = r.scene.cameras[j].model;
          const auto px = cam.project(cam.T_base_camera.inverse() * p);
          ASSERT_TRUE(!px || px->x() < -0.5 || px->y() < -0.5 || px->x() > cam.width - 0.5 || px->y() > cam.height - 0.5)
              << p.transpose() << " is far from the glass and in " << cam.name << "'s image";
        }
        ++unseen;
      }
    }
  EXPECT_GT(near, 0u);
  EXPECT_EQ(near + unseen, static_cast<std::size_t>(glass_after));
  std::size_t counted = 0;
  for (const auto& rej : rejections) {
    EXPECT_EQ(rej.id, 2u);
    EXPECT_NE(rej.from_camera, rej.by_camera);
    counted += rej.points;
  }
  // each rejected point is counted once per camera that contradicted it
  EXPECT_GE(counted, static_cast<std::size_t>(glass_total - glass_after));
}

TEST(Multiview, ConsistencyDropsTheFarReturnsOfASpecularObject) {
  Block metal;
  metal.material = Material::kSpecular;
  const Rig r = rig({metal}, 3);
  PipelineOptions o = noiseless();
  std::vector<LiftedView> lifted;
  Eigen::Index before = 0, after = 0;
  for (const auto& view : r.views) {
    lifted.push_back(liftView(r.scene.cameras[view.camera_index], view, o));
    before += pointsOf(lifted.back(), 1);
  }
  enforceConsistency(r.scene, r.views, &lifted, o);
  for (const auto& l : lifted) {
    after += pointsOf(l, 1);
    for (std::size_t k = 0; k < l.ids.size(); ++k)
      for (Eigen::Index c = 0; c < l.points[k].cols(); ++c) {
        const Eigen::Vector3d p = l.points[k].col(c);
        // a reflection that reads below the table is hidden from the others by the table (they
        // cannot tell); the pipeline's table band drops it
        if (p.z() < PipelineOptions{}.table_band_m) continue;
        const Eigen::Vector3d out = (p - metal.hi).cwiseMax(metal.lo - p).cwiseMax(0.0);
        ASSERT_LT(out.norm(), 1e-3) << "a far return was kept: " << p.transpose();
      }
  }
  // about a third were reflections; the true surface stays
  EXPECT_LT(after, before * 3 / 4);
  EXPECT_GT(after, before / 2);
}

TEST(Multiview, MaskDepthSharesCountValidPixels) {
  Block dark;
  dark.material = Material::kDark;
  Block box;
  box.id = 2;
  box.lo = Eigen::Vector3d(-0.03, 0.12, 0.0);
  box.hi = Eigen::Vector3d(0.03, 0.18, 0.12);
  const Rig r = rig({dark, box});
  const auto shares = countMaskDepths(r.views, noiseless());
  ASSERT_EQ(shares.size(), 2u);
  EXPECT_EQ(shares[0].first, 1u);
  EXPECT_GT(shares[0].second.mask_pixels, 100u);
  EXPECT_EQ(shares[0].second.valid_pixels, 0u);
  EXPECT_EQ(shares[1].second.valid_pixels, shares[1].second.mask_pixels);
}

// maskRegions (one pass for all ids) against a scan of the mask per id: rectangles and counts of
// ids in blobs, in speckles, split into parts, at the border, with large values; and no ids.
TEST(Multiview, MaskRegionsMatchAScanPerId) {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 20; ++trial) {
    InstanceMask m;
    m.width = 37 + trial * 7;
    m.height = 23 + trial * 3;
    m.ids.assign(static_cast<std::size_t>(m.width * m.height), 0);
    std::uniform_int_distribution<int> u(0, m.width - 1), v(0, m.height - 1), id_of(1, 6);
    const std::uint32_t ids[] = {0, 1, 2, 7, 300, 65535, 4000000000u};
    for (int blob = 0; blob < 8; ++blob) {
      const int u0 = u(rng), v0 = v(rng), u1 = std::min(m.width, u0 + 1 + u(rng) / 3), v1 = std::min(m.height, v0 + 1 + v(rng) / 3);
      const std::uint32_t id = ids[id_of(rng)];
      for (int y = v0; y < v1; ++y)
        for (int x = u0; x < u1; ++x) m.ids[static_cast<std::size_t>(y * m.width + x)] = id;
    }
    for (int speck = 0; speck < 30; ++speck) m.ids[static_cast<std::size_t>(v(rng) * m.width + u(rng))] = ids[id_of(rng)];
    const std::vector<MaskRegion> regions = maskRegions(m);
    std::vector<std::uint32_t> present;
    for (const std::uint32_t id : m.ids)
      if (id != 0 && std::find(present.begin(), present.end(), id) == present.end()) present.push_back(id);
    std::sort(present.begin(), present.end());
    ASSERT_EQ(regions.size(), present.size()) << trial;
    for (std::size_t k = 0; k < present.size(); ++k) {
      MaskRegion expected;
      expected.id = present[k];
      expected.u0 = m.width, expected.v0 = m.height;
      for (int y = 0; y < m.height; ++y)
        for (int x = 0; x < m.width; ++x)
          if (m.at(x, y) == present[k]) {
            expected.u0 = std::min(expected.u0, x), expected.u1 = std::max(expected.u1, x);
            expected.v0 = std::min(expected.v0, y), expected.v1 = std::max(expected.v1, y);
            ++expected.pixels;
          }
      const MaskRegion& got = regions[k];
      EXPECT_EQ(got.id, expected.id);
      EXPECT_EQ(got.u0, expected.u0) << expected.id;
      EXPECT_EQ(got.u1, expected.u1) << expected.id;
      EXPECT_EQ(got.v0, expected.v0) << expected.id;
      EXPECT_EQ(got.v1, expected.v1) << expected.id;
      EXPECT_EQ(got.pixels, expected.pixels) << expected.id;
    }
  }
  EXPECT_TRUE(maskRegions(InstanceMask{}).empty());
}

// The valid-depth counts compare float depths against the double limits: depths one float step
// either side of each limit, exactly at it, 0, NaN and infinity, against the comparison in double.
TEST(Multiview, MaskDepthSharesCountDepthsAtTheLimitsAsDoubleComparisonsDo) {
  // limits whose nearest float lies above them (0.1, 1.1), below (0.7), or is them (2.5)
  for (const auto& [min_m, max_m] : {std::pair<double, double>{0.1, 2.5}, std::pair<double, double>{0.7, 1.1}}) {
    PipelineOptions o;
    o.depth_min_m = min_m;
    o.depth_max_m = max_m;
    const float lo = static_cast<float>(min_m), hi = static_cast<float>(max_m);
    const float inf = std::numeric_limits<float>::infinity();
    const std::vector<float> depths = {lo, std::nextafter(lo, 0.0f), std::nextafter(lo, inf), hi, std::nextafter(hi, 0.0f),
                                       std::nextafter(hi, inf), 0.0f, -1.0f, std::nanf(""), inf, 1.0f, 0.9f};
    View view;
    view.depth.width = view.mask.width = static_cast<int>(depths.size());
    view.depth.height = view.mask.height = 2;
    view.depth.depth_m = depths;
    view.depth.depth_m.insert(view.depth.depth_m.end(), depths.begin(), depths.end());
    view.mask.ids.assign(depths.size(), 3);
    view.mask.ids.insert(view.mask.ids.end(), depths.size(), 0);  // the second row: no object
    std::size_t expected = 0;
    for (const float z : depths) expected += z > 0 && z >= o.depth_min_m && z <= o.depth_max_m;
    ASSERT_GE(expected, 3u);
    ASSERT_LE(expected, depths.size() - 5);
    const auto shares = countMaskDepths({view, view}, o);
    ASSERT_EQ(shares.size(), 1u);
    EXPECT_EQ(shares[0].first, 3u);
    EXPECT_EQ(shares[0].second.mask_pixels, 2 * depths.size());
    EXPECT_EQ(shares[0].second.valid_pixels, 2 * expected) << min_m << " " << max_m;
  }
}

TEST(Multiview, NearestClusterIsKept) {
  ObjectCloud cloud;
  const SceneCamera cam = lookAt("c", Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, 0));
  // a near patch of 400 points at z = 0.1 and a far one of 900 at z = -0.5 (1.5 m away)
  cloud.points_base.resize(3, 1300);
  for (int i = 0; i < 1300; ++i) {
    const double x = 0.005 * (i % 20), y = 0.005 * ((i / 20) % 20);
    cloud.points_base.col(i) = i < 400 ? Eigen::Vector3d(x, y, 0.1) : Eigen::Vector3d(x + 0.3, y, -0.5 + 0.001 * (i / 400));
  }
  PipelineOptions o;
  EXPECT_EQ(keepNearestCluster(&cloud, cam.model, o), 900u);
  ASSERT_EQ(cloud.points_base.cols(), 400);
  EXPECT_NEAR(cloud.points_base.row(2).maxCoeff(), 0.1, 1e-12);
  // a near speck below cluster_min_share is not a candidate
  ObjectCloud speck;
  speck.points_base.resize(3, 1000);
  for (int i = 0; i < 1000; ++i)
    speck.points_base.col(i) = i < 50 ? Eigen::Vector3d(0.001 * i, 0, 0.3) : Eigen::Vector3d(0.005 * (i % 30), 0.005 * (i / 30), 0.0);
  EXPECT_EQ(keepNearestCluster(&speck, cam.model, o), 50u);
  EXPECT_EQ(speck.points_base.cols(), 950);
}

void expectHoldsCorners(const OrientedBox& box, const Block& b) {
  for (int k = 0; k < 8; ++k) {
    const Eigen::Vector3d corner((k & 1) ? b.hi.x() : b.lo.x(), (k & 2) ? b.hi.y() : b.lo.y(), (k & 4) ? b.hi.z() : b.lo.z());
    EXPECT_TRUE(box.contains(corner, 1e-4)) << "corner " << k;
  }
}

// The box of the visual hull holds the whole block, and is within a small factor of it.
void expectHullHolds(const Block& b, const Rig& r, double max_ratio) {
  PipelineOptions o = noiseless();
  constraints::Plane table;
  table.normal = Eigen::Vector3d::UnitZ();
  table.offset_m = 0.0;
  auto hull = visualHull(r.scene, r.views, b.id, table, std::nullopt, o);
  ASSERT_TRUE(hull) << hull.message();
  EXPECT_EQ(hull->constraining_cameras, r.views.size());
  auto box = fitBox(hull->samples_base);
  ASSERT_TRUE(box) << box.message();
  OrientedBox grown = *box;
  coverSilhouettes(&grown, r.scene, r.views, b.id, o);
  expectHoldsCorners(grown, b);
  const double truth = (b.hi - b.lo).prod();
  EXPECT_LE(grown.volume(), max_ratio * truth) << grown.size_m.transpose();
  // nothing below the table (but the plane's uncertainty)
  for (Eigen::Index i = 0; i < hull->samples_base.cols(); ++i) ASSERT_GE(hull->samples_base(2, i), -o.support_depth_m - 1e-9);
}

// The brute-force reference of clusterLabels: points whose cells (floor((p - min) * (1 / cell))) differ
// by at most one on every axis are joined, over every pair; components numbered in the order of
// their lowest cell, as clusterLabels numbers them.
std::vector<std::uint32_t> referenceClusters(const Eigen::Matrix3Xd& pts, double cell_m) {
  const Eigen::Index n = pts.cols();
  const Eigen::Vector3d lo = pts.rowwise().minCoeff();
  std::vector<Eigen::Vector3d> cell(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) cell[static_cast<std::size_t>(i)] = ((pts.col(i) - lo) * (1.0 / cell_m)).array().floor();
  std::vector<std::size_t> parent(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = i;
  const auto find = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a];
    return a;
  };
  for (std::size_t i = 0; i < parent.size(); ++i)
    for (std::size_t j = i + 1; j < parent.size(); ++j)
      if ((cell[i] - cell[j]).cwiseAbs().maxCoeff() <= 1) parent[find(j)] = find(i);
  // each component's lowest cell, lexicographically (x, y, z)
  const auto less = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
    return std::lexicographical_compare(a.data(), a.data() + 3, b.data(), b.data() + 3);
  };
  std::vector<std::size_t> roots;
  std::vector<Eigen::Vector3d> lowest;
  std::vector<std::size_t> root_of(parent.size());
  for (std::size_t i = 0; i < parent.size(); ++i) {
    const std::size_t r = find(i);
    const auto it = std::find(roots.begin(), roots.end(), r);
    root_of[i] = static_cast<std::size_t>(it - roots.begin());
    if (it == roots.end()) {
      roots.push_back(r);
      lowest.push_back(cell[i]);
    } else if (less(cell[i], lowest[root_of[i]])) {
      lowest[root_of[i]] = cell[i];
    }
  }
  std::vector<std::size_t> rank(roots.size());
  for (std::size_t a = 0; a < roots.size(); ++a)
    for (std::size_t b = 0; b < roots.size(); ++b) rank[a] += less(lowest[b], lowest[a]) ? 1 : 0;
  std::vector<std::uint32_t> label(parent.size());
  for (std::size_t i = 0; i < parent.size(); ++i) label[i] = static_cast<std::uint32_t>(rank[root_of[i]]);
  return label;
}

TEST(Multiview, ClustersMatchTheBruteForceReference) {
  std::mt19937 rng(1010);
  for (int trial = 0; trial < 40; ++trial) {
    // clumps of points of every size and spread, some touching, some apart, some over metres
    std::uniform_int_distribution<int> clumps_of(1, 8), points_of(1, 60);
    std::uniform_real_distribution<double> centre(-0.3, 0.3), spread(0.001, 0.05), unit(-1, 1);
    const double scale = trial % 5 == 4 ? 20.0 : 1.0;  // every fifth trial spread over tens of metres
    std::vector<Eigen::Vector3d> points;
    const int clumps = clumps_of(rng);
    for (int c = 0; c < clumps; ++c) {
      const Eigen::Vector3d mid(scale * centre(rng), scale * centre(rng), scale * centre(rng));
      const double s = spread(rng);
      for (int k = points_of(rng); k > 0; --k) points.push_back(mid + s * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    }
    Eigen::Matrix3Xd pts(3, static_cast<Eigen::Index>(points.size()));
    for (std::size_t i = 0; i < points.size(); ++i) pts.col(static_cast<Eigen::Index>(i)) = points[i];
    const double cell_m = trial % 3 == 0 ? 0.02 : 0.01;
    EXPECT_EQ(internal::clusterLabels(pts, cell_m), referenceClusters(pts, cell_m)) << "trial " << trial;
  }
  // diagonal neighbours in every direction join; two cells apart do not
  Eigen::Matrix3Xd pts(3, 4);
  pts.col(0) << 0.0, 0.015, 0.0;       // cell (0, 1, 0) (the cells start at the cloud's minimum)
  pts.col(1) << 0.015, 0.0, 0.015;     // (1, 0, 1): (+1, -1, +1) from the first
  pts.col(2) << 0.025, 0.015, 0.025;   // (2, 1, 2): (+1, +1, +1) from the second
  pts.col(3) << 0.045, 0.015, 0.025;   // (4, 1, 2): two cells past the third
  EXPECT_EQ(internal::clusterLabels(pts, 0.01), (std::vector<std::uint32_t>{0, 0, 0, 1}));
  EXPECT_TRUE(internal::clusterLabels(Eigen::Matrix3Xd(3, 0), 0.01).empty());
}

// PCL's Euclidean clustering (pcl::EuclideanClusterExtraction), the tool one would reach for to
// split a single view's depths, joins points closer than its tolerance; our cells join every
// such pair too (their cells differ by at most one on each axis), and some pairs up to
// 2 sqrt(3) cells apart. So with the tolerance one cell, every PCL cluster lies inside one of
// ours, and ours are unions of PCL's. (Ours is linear in the points; PCL's radius searches are not:
// slow_input_benchmark, BM_Cluster vs BM_PclCluster.)
TEST(Multiview, ClustersAreUnionsOfPclEuclideanClusters) {
  std::mt19937 rng(1011);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int trial = 0; trial < 10; ++trial) {
    // blobs of 300 points, some touching, some 3 to 10 cm apart
    std::vector<Eigen::Vector3d> points;
    for (int blob = 0; blob < 6; ++blob) {
      const Eigen::Vector3d mid(0.08 * blob + 0.02 * unit(rng), 0.05 * unit(rng), 0.02 * unit(rng));
      for (int k = 0; k < 300; ++k) points.push_back(mid + 0.015 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng)));
    }
    Eigen::Matrix3Xd pts(3, static_cast<Eigen::Index>(points.size()));
    auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    for (std::size_t i = 0; i < points.size(); ++i) {
      pts.col(static_cast<Eigen::Index>(i)) = points[i];
      cloud->push_back(pcl::PointXYZ(static_cast<float>(points[i].x()), static_cast<float>(points[i].y()),
                                     static_cast<float>(points[i].z())));
    }
    const double cell_m = 0.02;
    const std::vector<std::uint32_t> ours = internal::clusterLabels(pts, cell_m);
    pcl::EuclideanClusterExtraction<pcl::PointXYZ> extraction;
    auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
    extraction.setClusterTolerance(cell_m * (1 - 1e-4));  // float coordinates: a hair inside a cell
    extraction.setMinClusterSize(1);
    extraction.setSearchMethod(tree);
    extraction.setInputCloud(cloud);
    std::vector<pcl::PointIndices> theirs;
    extraction.extract(theirs);
    std::size_t covered = 0;
    for (const auto& cluster : theirs) {
      ASSERT_FALSE(cluster.indices.empty());
      const std::uint32_t label = ours[static_cast<std::size_t>(cluster.indices.front())];
      for (const auto i : cluster.indices) EXPECT_EQ(ours[static_cast<std::size_t>(i)], label) << "trial " << trial;
      covered += cluster.indices.size();
    }
    EXPECT_EQ(covered, points.size());
    // and ours are not one blob: the blobs 8 cm apart stay apart
    const std::size_t components = *std::max_element(ours.begin(), ours.end()) + std::size_t{1};
    EXPECT_GE(components, 2u) << "trial " << trial;
    EXPECT_LE(components, theirs.size()) << "trial " << trial;
  }
}

TEST(Multiview, VisualHullOfADarkObjectHoldsIt) {
  Block dark;
  dark.material = Material::kDark;
  const Rig r = rig({dark}, 4);
  expectHullHolds(dark, r, 2.5);
}

TEST(Multiview, VisualHullOfATransparentObjectStopsAtTheSurfaceSeenThroughIt) {
  Block glass;
  glass.material = Material::kTransparent;
  const Rig r = rig({glass}, 3);
  expectHullHolds(glass, r, 3.0);
}

TEST(Multiview, OneViewGivesTheConeDownToTheTable) {
  Block dark;
  dark.material = Material::kDark;
  const Rig r = rig({dark}, 1);
  constraints::Plane table;
  auto hull = visualHull(r.scene, r.views, 1, table, std::nullopt, noiseless());
  ASSERT_TRUE(hull) << hull.message();
  EXPECT_EQ(hull->constraining_cameras, 1u);
  // the cone reaches from near the camera down to the table
  const Eigen::Vector3d eye = r.scene.cameras[0].model.T_base_camera.translation();
  double nearest = 1e9, lowest = 1e9;
  for (Eigen::Index i = 0; i < hull->samples_base.cols(); ++i) {
    nearest = std::min(nearest, (hull->samples_base.col(i) - eye).norm());
    lowest = std::min(lowest, hull->samples_base(2, i));
  }
  EXPECT_LT(nearest, 0.2);
  EXPECT_NEAR(lowest, 0.0, 0.005);
}

// A region known to hold the object (live mode: its tracked box grown by the furthest it can have
// moved) clips the rays: from one camera the hull is then the cone's part inside the region,
// which still holds the whole block, instead of the cone from near the camera to the table. A
// region the cone misses leaves no sample: an error, on which the pipeline uses the whole hull.
TEST(Multiview, AHullInsideARegionIsTheConesPartInIt) {
  Block dark;
  dark.material = Material::kDark;
  const Rig r = rig({dark}, 1);
  constraints::Plane table;
  const PipelineOptions o = noiseless();
  OrientedBox region;
  region.center_base = 0.5 * (dark.lo + dark.hi);
  region.size_m = (dark.hi - dark.lo).array() + 0.06;  // 3 cm on every side
  region.R_base_box = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();  // not axis-aligned
  region.size_m += Eigen::Vector3d(0.03, 0.03, 0);  // still holds the block turned by 0.3 rad
  auto whole = visualHull(r.scene, r.views, dark.id, table, std::nullopt, o);
  auto inside = visualHull(r.scene, r.views, dark.id, table, std::nullopt, o, nullptr, &region);
  ASSERT_TRUE(whole && inside) << (whole ? inside.message() : whole.message());
  for (Eigen::Index i = 0; i < inside->samples_base.cols(); ++i)
    ASSERT_TRUE(region.contains(inside->samples_base.col(i), 1e-9)) << inside->samples_base.col(i).transpose();
  auto box = fitBox(inside->samples_base);
  ASSERT_TRUE(box) << box.message();
  OrientedBox grown = *box;
  coverSilhouettes(&grown, r.scene, r.views, dark.id, o);
  expectHoldsCorners(grown, dark);
  const double whole_volume = fitBox(whole->samples_base).value().volume();
  EXPECT_LT(grown.volume(), 0.25 * whole_volume) << grown.size_m.transpose();
  EXPECT_LE(grown.volume(), region.volume());
  // a region beside the cone
  region.center_base += Eigen::Vector3d(0, 0.5, 0);
  auto missed = visualHull(r.scene, r.views, dark.id, table, std::nullopt, o, nullptr, &region);
  ASSERT_FALSE(missed);
  EXPECT_NE(missed.message().find("empty"), std::string::npos) << missed.message();
}

TEST(Multiview, VisualHullOfAnUnseenObjectIsAnError) {
  const Rig r = rig({Block{}}, 2);
  auto hull = visualHull(r.scene, r.views, 7, std::nullopt, std::nullopt, noiseless());
  ASSERT_FALSE(hull);
  EXPECT_NE(hull.message().find("in no mask"), std::string::npos) << hull.message();
}

TEST(Multiview, SilhouetteCoverGrowsATooSmallBoxAndLeavesACoveringOne) {
  Block b;
  const Rig r = rig({b}, 3);
  PipelineOptions o = noiseless();
  o.silhouette_dilate_px = 0.0;
  // the block shrunk by 1 cm on every side
  OrientedBox small;
  small.center_base = (b.lo + b.hi) / 2;
  small.size_m = (b.hi - b.lo).array() - 0.02;
  const double growth = coverSilhouettes(&small, r.scene, r.views, b.id, o);
  EXPECT_GT(growth, 0.005);
  // every mask pixel's ray now meets the box: sample them
  for (const auto& view : r.views) {
    const auto& cam = r.scene.cameras[view.camera_index].model;
    for (int y = 0; y < view.mask.height; ++y)
      for (int x = 0; x < view.mask.width; ++x) {
        if (view.mask.at(x, y) != b.id) continue;
        const Eigen::Vector3d o3 = cam.T_base_camera.translation();
        const Eigen::Vector3d d = cam.T_base_camera.linear() * Eigen::Vector3d((x - cam.cx()) / cam.fx(), (y - cam.cy()) / cam.fy(), 1);
        Block hull_box;
        const Eigen::Matrix3d R = small.R_base_box;
        // the box in its own frame is axis-aligned: test the ray there
        hull_box.lo = -small.size_m / 2 - Eigen::Vector3d::Constant(1e-9);
        hull_box.hi = small.size_m / 2 + Eigen::Vector3d::Constant(1e-9);
        ASSERT_TRUE(std::isfinite(hitBlock(hull_box, R.transpose() * (o3 - small.center_base), R.transpose() * d)))
            << cam.name << " pixel " << x << "," << y;
      }
  }
  // the true block (grown by a pixel's footprint) already covers its masks: it does not move
  OrientedBox whole;
  whole.center_base = (b.lo + b.hi) / 2;
  whole.size_m = (b.hi - b.lo).array() + 0.01;
  EXPECT_EQ(coverSilhouettes(&whole, r.scene, r.views, b.id, o), 0.0);
}

TEST(Multiview, VerdictNamesAreStable) {
  EXPECT_STREQ(toString(ViewVerdict::kContradicted), "contradicted");
  EXPECT_STREQ(toString(ViewVerdict::kInMask), "in_mask");
}

}  // namespace
}  // namespace tangent::perception
