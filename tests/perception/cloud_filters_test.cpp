// The cleaning and plane stages (cloud_filters.cpp) against PCL itself and against brute force.
// The voxel grid, the statistical outlier removal and the RANSAC plane are our own
// implementations of PCL's definitions (pcl::VoxelGrid, pcl::StatisticalOutlierRemoval,
// pcl::SACSegmentation with SACMODEL_PLANE); the library does not link PCL, the tests do. On the
// same cloud both must keep the same points, on the raw points (voxel_m = 0) and on the production
// path (4 mm voxel centroids); our RANSAC table plane must agree with PCL's plane. Clouds spread
// over metres, with isolated points, duplicates and a range beyond the packed voxel keys, must
// give what a brute-force evaluation of the definitions gives.
#include <gtest/gtest.h>

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <vector>

#include "tangent/perception/pipeline.hpp"

namespace tangent::perception {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr toPcl(const Eigen::Matrix3Xd& points) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  for (Eigen::Index i = 0; i < points.cols(); ++i)
    cloud->push_back(pcl::PointXYZ(static_cast<float>(points(0, i)), static_cast<float>(points(1, i)),
                                   static_cast<float>(points(2, i))));
  return cloud;
}

// a box surface with depth-like noise, plus stray points around it
Eigen::Matrix3Xd noisyBoxWithStrays(std::mt19937* rng, int surface, int strays) {
  std::uniform_real_distribution<double> u(-0.05, 0.05), far(-0.3, 0.3);
  std::normal_distribution<double> noise(0.0, 0.001);
  std::uniform_int_distribution<int> face(0, 5);
  Eigen::Matrix3Xd p(3, surface + strays);
  for (int i = 0; i < surface; ++i) {
    Eigen::Vector3d q(u(*rng), u(*rng), u(*rng));
    const int f = face(*rng);
    q[f / 2] = (f % 2 ? 0.05 : -0.05) + noise(*rng);
    p.col(i) = q;
  }
  for (int i = 0; i < strays; ++i) p.col(surface + i) = Eigen::Vector3d(far(*rng), far(*rng), far(*rng));
  return p;
}

using VoxelKey = std::array<std::int64_t, 3>;

VoxelKey voxelOf(const Eigen::Vector3d& p, double voxel_m) {
  const Eigen::Vector3d c = (p / voxel_m).array().floor();
  return {static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()), static_cast<std::int64_t>(c.z())};
}

// PCL's scores by brute force: per point the mean distance to its k nearest others (the k + 1
// smallest distances include itself at 0; summed in ascending order, as PCL sums), as a float
std::vector<float> bruteForceScores(const Eigen::Matrix3Xd& points, int k) {
  const Eigen::Index n = points.cols();
  std::vector<float> scores(static_cast<std::size_t>(n));
  std::vector<double> d(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = 0; j < n; ++j) d[static_cast<std::size_t>(j)] = (points.col(j) - points.col(i)).norm();
    std::nth_element(d.begin(), d.begin() + k, d.end());
    std::sort(d.begin(), d.begin() + k + 1);
    double s = 0;
    for (int j = 1; j <= k; ++j) s += d[static_cast<std::size_t>(j)];
    scores[static_cast<std::size_t>(i)] = static_cast<float>(s / k);
  }
  return scores;
}

// PCL's threshold on the scores: mean + stddev_mul * sample standard deviation
double threshold(const std::vector<float>& scores, double stddev_mul) {
  double sum = 0, sq = 0;
  for (const float s : scores) {
    sum += s;
    sq += s * s;
  }
  const double n = static_cast<double>(scores.size());
  return sum / n + stddev_mul * std::sqrt((sq - sum * sum / n) / (n - 1));
}

// cleanCloud must keep exactly the centroids (and their raw points) that brute force keeps: the
// voxel grid alone (outlier_neighbours = 0) gives the centroids, in the order cleanCloud keeps them
void expectCleanedAsBruteForce(const Eigen::Matrix3Xd& raw, const PipelineOptions& options) {
  ObjectCloud grid;
  grid.points_base = raw;
  PipelineOptions grid_only = options;
  grid_only.outlier_neighbours = 0;
  cleanCloud(&grid, grid_only);
  const Eigen::Matrix3Xd centroids = grid.fit_points;
  const std::vector<float> scores = bruteForceScores(centroids, options.outlier_neighbours);
  const double limit = threshold(scores, options.outlier_stddev);
  std::set<VoxelKey> dropped;
  std::vector<Eigen::Index> kept;
  for (Eigen::Index v = 0; v < centroids.cols(); ++v) {
    if (scores[static_cast<std::size_t>(v)] <= limit)
      kept.push_back(v);
    else
      dropped.insert(options.voxel_m > 0 ? voxelOf(centroids.col(v), options.voxel_m) : VoxelKey{v, 0, 0});
  }
  ASSERT_FALSE(dropped.empty());  // the cloud has outliers

  ObjectCloud cloud;
  cloud.points_base = raw;
  cleanCloud(&cloud, options);
  ASSERT_EQ(cloud.fit_points.cols(), static_cast<Eigen::Index>(kept.size()));
  for (std::size_t j = 0; j < kept.size(); ++j)
    ASSERT_EQ(cloud.fit_points.col(static_cast<Eigen::Index>(j)), centroids.col(kept[j])) << j;
  // the raw points of the kept voxels, in their order
  std::vector<Eigen::Index> raw_kept;
  for (Eigen::Index i = 0; i < raw.cols(); ++i) {
    const VoxelKey key = options.voxel_m > 0 ? voxelOf(raw.col(i), options.voxel_m) : VoxelKey{i, 0, 0};
    if (!dropped.count(key)) raw_kept.push_back(i);
  }
  ASSERT_EQ(cloud.points_base.cols(), static_cast<Eigen::Index>(raw_kept.size()));
  for (std::size_t j = 0; j < raw_kept.size(); ++j)
    ASSERT_EQ(cloud.points_base.col(static_cast<Eigen::Index>(j)), raw.col(raw_kept[j])) << j;
}

// What a D435 gives in the mask of a glass container (issue #10): a dense patch of the container
// itself at 0.55 m, the floor (0.8 to 4 m) and the wall (4 m) behind it, sparse and noisier with
// depth (sigma 0.002 z^2), and isolated speckle anywhere between: 0.2 x 3.5 x 1 m.
Eigen::Matrix3Xd spreadCloud(std::mt19937* rng, int speckle) {
  std::normal_distribution<double> g(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Eigen::Vector3d> p;
  for (double x = -0.05; x < 0.05; x += 0.002)
    for (double z = 0.3; z < 0.6; z += 0.002) p.emplace_back(x, 0.55 + 0.0006 * g(*rng), z);
  for (double x = -0.1; x < 0.1; x += 0.01)
    for (double z = 0.0; z < 1.0; z += 0.01) p.emplace_back(x, 4.0 + 0.032 * g(*rng), z);
  for (double y = 0.8; y < 4.0; y += 0.006 * y)
    for (double x = -0.1; x < 0.1; x += 0.012) p.emplace_back(x, y, 0.002 * y * y * g(*rng));
  for (int i = 0; i < speckle; ++i) p.emplace_back(0.2 * u(*rng) - 0.1, 0.5 + 3.5 * u(*rng), u(*rng));
  Eigen::Matrix3Xd m(3, static_cast<Eigen::Index>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) m.col(static_cast<Eigen::Index>(i)) = p[i];
  return m;
}

TEST(CloudFilters, OutlierRemovalKeepsTheSamePointsAsPcl) {
  std::mt19937 rng(17);
  for (int trial = 0; trial < 5; ++trial) {
    const Eigen::Matrix3Xd points = noisyBoxWithStrays(&rng, 3000 + 500 * trial, 40);
    PipelineOptions options;
    options.voxel_m = 0;  // the decision on the raw points, so that both see the same cloud
    ObjectCloud cloud;
    cloud.points_base = points;
    cleanCloud(&cloud, options);

    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(toPcl(points));
    sor.setMeanK(options.outlier_neighbours);
    sor.setStddevMulThresh(options.outlier_stddev);
    pcl::Indices kept;
    sor.filter(kept);

    // compare as point sets (ours keeps the input order, PCL returns indices)
    std::set<std::array<double, 3>> ours, theirs;
    for (Eigen::Index i = 0; i < cloud.points_base.cols(); ++i)
      ours.insert({cloud.points_base(0, i), cloud.points_base(1, i), cloud.points_base(2, i)});
    for (auto i : kept) theirs.insert({points(0, i), points(1, i), points(2, i)});
    std::size_t differ = 0;
    for (const auto& p : ours) differ += theirs.count(p) ? 0 : 1;
    for (const auto& p : theirs) differ += ours.count(p) ? 0 : 1;
    // float scores on both sides: a point exactly at the threshold may fall either way
    EXPECT_LE(differ, 2u) << "trial " << trial << ": ours kept " << ours.size() << ", PCL " << theirs.size();
    EXPECT_LT(ours.size(), static_cast<std::size_t>(points.cols()));  // the strays went
  }
}

TEST(CloudFilters, TablePlaneAgreesWithPclsRansac) {
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  std::normal_distribution<double> noise(0.0, 0.002);
  const Eigen::Vector3d n = (Eigen::AngleAxisd(0.05, Eigen::Vector3d::UnitY()) * Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d e1 = n.unitOrthogonal(), e2 = n.cross(e1);
  Eigen::Matrix3Xd points(3, 30000);
  for (int i = 0; i < 24000; ++i) points.col(i) = 0.02 * n + u(rng) * e1 + u(rng) * e2 + noise(rng) * n;
  for (int i = 24000; i < 30000; ++i) points.col(i) = Eigen::Vector3d(u(rng), u(rng), 0.1 + std::abs(u(rng)));
  PipelineOptions options;
  auto ours = detectPlane(points, Eigen::Vector3d(0, 0, 2), options);
  ASSERT_TRUE(ours) << ours.message();

  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(options.plane_threshold_m);
  seg.setMaxIterations(500);
  seg.setInputCloud(toPcl(points));
  pcl::PointIndices inliers;
  pcl::ModelCoefficients c;
  seg.segment(inliers, c);
  ASSERT_EQ(c.values.size(), 4u);
  Eigen::Vector3d pcl_normal(c.values[0], c.values[1], c.values[2]);
  double pcl_offset = -c.values[3] / pcl_normal.norm();
  pcl_normal.normalize();
  if (pcl_normal.z() < 0) {
    pcl_normal = -pcl_normal;
    pcl_offset = -pcl_offset;
  }
  EXPECT_GT(ours->normal.dot(pcl_normal), std::cos(0.1 * M_PI / 180));
  EXPECT_NEAR(ours->offset_m, pcl_offset, 0.001);
  EXPECT_GT(ours->normal.dot(n), std::cos(0.1 * M_PI / 180));  // and both find the true plane
  EXPECT_NEAR(ours->offset_m, 0.02, 0.001);
}

// Issue #10: a mask spread over metres (the container, the floor and wall behind it, speckle in
// between) took seconds in the outlier removal (a grid of 1 cm cells walked shells of empty cells
// out to each isolated point's neighbours). Now a sparse cloud goes to a k-d tree, and a dense
// one to the grid, whose queries without k neighbours within a cell go to the tree: both must
// keep exactly what brute force keeps, on the production path (4 mm voxel centroids).
TEST(CloudFilters, SpreadCloudIsCleanedAsBruteForceCleansIt) {
  std::mt19937 rng(31);
  const Eigen::Matrix3Xd raw = spreadCloud(&rng, 600);
  const Eigen::Vector3d extent = raw.rowwise().maxCoeff() - raw.rowwise().minCoeff();
  ASSERT_GT(extent.y(), 3.0);  // metres, not centimetres
  expectCleanedAsBruteForce(raw, PipelineOptions{});
}

TEST(CloudFilters, DenseCloudWithIsolatedPointsIsCleanedAsBruteForceCleansIt) {
  std::mt19937 rng(33);
  // a box surface (5.5 centroids per occupied 1 cm cell: the grid) with strays up to 0.3 m away,
  // and a few far off (the tree, for the queries the grid cannot answer)
  Eigen::Matrix3Xd raw = noisyBoxWithStrays(&rng, 40000, 100);
  raw.conservativeResize(3, raw.cols() + 3);
  raw.rightCols(3) << 2.0, -1.5, 0.3, 0.1, 3.0, -2.0, -1.0, 0.5, 2.5;
  expectCleanedAsBruteForce(raw, PipelineOptions{});
}

// Exact duplicates (distance 0 to as many points as there are copies) and one point repeated more
// often than k: the search must end (ties at the k-th distance are not searched for) and score
// them as brute force does.
TEST(CloudFilters, DuplicatePointsAreScoredAsBruteForceScoresThem) {
  std::mt19937 rng(37);
  std::normal_distribution<double> g(0.0, 0.01);
  std::uniform_real_distribution<double> u(-0.3, 0.3);
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < 600; ++i) {
    const Eigen::Vector3d q(g(rng), g(rng), g(rng));
    for (int copy = 0; copy <= i % 4; ++copy) p.push_back(q);
  }
  for (int i = 0; i < 200; ++i) p.emplace_back(0.02, 0.02, 0.02);  // one point, 200 times
  for (int i = 0; i < 30; ++i) p.emplace_back(u(rng), u(rng), u(rng));
  Eigen::Matrix3Xd raw(3, static_cast<Eigen::Index>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) raw.col(static_cast<Eigen::Index>(i)) = p[i];
  PipelineOptions options;
  options.voxel_m = 0;  // every point scored
  expectCleanedAsBruteForce(raw, options);
}

// The voxels are found by sorting packed keys (the voxel coordinates relative to the cloud's
// lowest voxel), or by comparing the coordinates when they do not fit in 64 bits: both must give
// the centroids of an ordered map of voxels (sums in point order, voxels in key order), on a
// cloud spread over 40 m and one spread over 2000 km.
TEST(CloudFilters, VoxelGridOverAnyRangeMatchesAnOrderedMapOfVoxels) {
  for (const double range_m : {40.0, 2.0e6}) {
    std::mt19937 rng(41);
    std::uniform_real_distribution<double> u(-range_m / 2, range_m / 2), near(-0.01, 0.01);
    const int n = 20000;
    Eigen::Matrix3Xd raw(3, n);
    for (int i = 0; i < n; ++i)  // clumps of four points around spread-out seeds
      raw.col(i) = i % 4 == 0 ? Eigen::Vector3d(u(rng), u(rng), u(rng))
                              : Eigen::Vector3d(raw.col(i - i % 4) + Eigen::Vector3d(near(rng), near(rng), near(rng)));
    PipelineOptions options;
    options.outlier_neighbours = 0;  // the grid alone
    ObjectCloud cloud;
    cloud.points_base = raw;
    cleanCloud(&cloud, options);
    std::map<VoxelKey, std::pair<Eigen::Vector3d, int>> voxels;
    for (int i = 0; i < n; ++i) {
      auto& [sum, count] = voxels[voxelOf(raw.col(i), options.voxel_m)];
      if (count == 0) sum.setZero();
      sum += raw.col(i);
      ++count;
    }
    ASSERT_EQ(static_cast<std::size_t>(cloud.fit_points.cols()), voxels.size()) << range_m;
    Eigen::Index j = 0;
    for (const auto& [key, voxel] : voxels)
      ASSERT_EQ(cloud.fit_points.col(j++), voxel.first / voxel.second) << range_m << " voxel " << j;
  }
}

// The production path against PCL: pcl::VoxelGrid (4 mm leaves) and then
// pcl::StatisticalOutlierRemoval (k = 16, 2.5 sigma) on its centroids, against cleanCloud with
// the pipeline's defaults. They differ by definition in three places, and this is what is
// compared:
//  1. Binning: PCL puts a point in leaf floor(float(p) * (1 / 0.004f)), in float; we use
//     floor(p / 0.004) in double. The two agree except within about 1e-5 of a voxel from a face,
//     so every test point is first moved at least 0.01 voxel (40 um) off the faces; then the
//     occupied voxels must be the same set (compared by voxel: PCL lists its leaves in z, y, x
//     index order, we list ours in lexicographic x, y, z order).
//  2. Centroids: PCL sums float coordinates (pcl::CentroidPoint), we sum doubles. Each centroid
//     must agree within 2e-6 m, four float ulps at 4 m from the origin (seen: 2.4e-7 m).
//  3. The outlier decision: PCL scores its float centroids with float squared distances (FLANN),
//     we score double centroids in double. The kept centroids must be the same, except centroids
//     whose score (by brute force on our centroids) is within 0.1 % of the threshold: float
//     centroids move neighbour distances of a few millimetres by up to a relative 1e-4.
// PCL also refuses a cloud that spans more than 2^31 leaves (it warns and returns the input
// unchanged: 5.2 m in every direction at 4 mm); ours has no such limit. These clouds span less.
TEST(CloudFilters, VoxelGridAndOutlierRemovalOnCentroidsMatchPcl) {
  std::mt19937 rng(43);
  const PipelineOptions options;  // the production path: 4 mm voxels, k = 16, 2.5 sigma
  const double v = options.voxel_m;
  for (int trial = 0; trial < 2; ++trial) {
    Eigen::Matrix3Xd raw = trial == 0 ? noisyBoxWithStrays(&rng, 40000, 300) : spreadCloud(&rng, 400);
    for (Eigen::Index i = 0; i < raw.cols(); ++i)
      for (Eigen::Index a = 0; a < 3; ++a) {
        const double cell = std::floor(raw(a, i) / v), frac = raw(a, i) / v - cell;
        raw(a, i) = (cell + std::clamp(frac, 0.01, 0.99)) * v;
      }
    ObjectCloud grid;
    grid.points_base = raw;
    PipelineOptions grid_only = options;
    grid_only.outlier_neighbours = 0;
    cleanCloud(&grid, grid_only);
    const Eigen::Matrix3Xd& centroids = grid.fit_points;
    ObjectCloud cleaned;
    cleaned.points_base = raw;
    cleanCloud(&cleaned, options);

    pcl::VoxelGrid<pcl::PointXYZ> voxel_grid;
    voxel_grid.setInputCloud(toPcl(raw));
    const auto leaf = static_cast<float>(v);
    voxel_grid.setLeafSize(leaf, leaf, leaf);
    auto pcl_centroids = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
    voxel_grid.filter(*pcl_centroids);
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
    sor.setInputCloud(pcl_centroids);
    sor.setMeanK(options.outlier_neighbours);
    sor.setStddevMulThresh(options.outlier_stddev);
    pcl::Indices pcl_kept;
    sor.filter(pcl_kept);

    // 1 and 2: the same voxels, the same centroids within float rounding
    std::map<VoxelKey, Eigen::Index> ours;
    for (Eigen::Index c = 0; c < centroids.cols(); ++c) ours[voxelOf(centroids.col(c), v)] = c;
    ASSERT_EQ(ours.size(), static_cast<std::size_t>(centroids.cols()));
    ASSERT_EQ(pcl_centroids->size(), ours.size()) << "trial " << trial;
    double worst = 0.0;
    for (const auto& q : *pcl_centroids) {
      const Eigen::Vector3d p(q.x, q.y, q.z);
      const auto it = ours.find(voxelOf(p, v));
      ASSERT_NE(it, ours.end()) << "trial " << trial << ": PCL has a voxel we do not";
      worst = std::max(worst, (p - centroids.col(it->second)).cwiseAbs().maxCoeff());
    }
    EXPECT_LE(worst, 2e-6) << "trial " << trial;

    // 3: the same decisions, but for scores at the threshold
    std::set<VoxelKey> ours_kept, pcl_voxels_kept;
    for (Eigen::Index c = 0; c < cleaned.fit_points.cols(); ++c) ours_kept.insert(voxelOf(cleaned.fit_points.col(c), v));
    for (const auto i : pcl_kept) {
      const auto& q = (*pcl_centroids)[static_cast<std::size_t>(i)];
      pcl_voxels_kept.insert(voxelOf(Eigen::Vector3d(q.x, q.y, q.z), v));
    }
    const std::vector<float> scores = bruteForceScores(centroids, options.outlier_neighbours);
    const double limit = threshold(scores, options.outlier_stddev);
    std::size_t differ = 0;
    for (const auto& [key, c] : ours) {
      if (ours_kept.count(key) == pcl_voxels_kept.count(key)) continue;
      ++differ;
      EXPECT_NEAR(scores[static_cast<std::size_t>(c)], limit, 1e-3 * limit) << "trial " << trial;
    }
    EXPECT_LE(differ, 3u) << "trial " << trial;  // seen: 0 of 5578 and of 9047
    EXPECT_LT(ours_kept.size(), ours.size()) << "trial " << trial;  // outliers went
    EXPECT_GT(ours_kept.size(), ours.size() * 9 / 10) << "trial " << trial;
  }
}

}  // namespace
}  // namespace tangent::perception
