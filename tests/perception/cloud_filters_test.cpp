// The cleaning and plane stages against PCL itself: our statistical outlier removal implements
// pcl::StatisticalOutlierRemoval's definition on a hash grid (faster, and without PCL in the
// library), so on the same cloud both must keep the same points; our RANSAC table plane must agree
// with pcl::SACSegmentation's plane.
#include <gtest/gtest.h>

#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Geometry>

#include <random>
#include <set>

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

}  // namespace
}  // namespace tangent::perception
