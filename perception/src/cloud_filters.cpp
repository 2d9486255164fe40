// The PCL stages of the pipeline (kept in this one file: PCL headers are slow to compile).
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/segmentation/sac_segmentation.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "tangent/perception/pipeline.hpp"

namespace tangent::perception {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr toPcl(const Eigen::Ref<const Eigen::Matrix3Xd>& points) {
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(static_cast<std::size_t>(points.cols()));
  for (Eigen::Index i = 0; i < points.cols(); ++i) {
    auto& p = (*cloud)[static_cast<std::size_t>(i)];
    p.x = static_cast<float>(points(0, i));
    p.y = static_cast<float>(points(1, i));
    p.z = static_cast<float>(points(2, i));
  }
  return cloud;
}

}  // namespace

void cleanCloud(ObjectCloud* cloud, const PipelineOptions& options) {
  const Eigen::Matrix3Xd& raw = cloud->points_base;
  const Eigen::Index n = raw.cols();
  cloud->fit_points.resize(3, 0);
  if (n == 0) return;

  // voxel grid: points sorted by voxel, one centroid per voxel; voxel_of[i] remembers which
  // centroid stands for raw point i, so the outlier decision on centroids carries back to the
  // raw points (which the box must contain, not only the centroids)
  std::vector<Eigen::Index> voxel_of(static_cast<std::size_t>(n));
  Eigen::Matrix3Xd centroids;
  if (options.voxel_m > 0) {
    using Key = std::array<std::int64_t, 3>;
    std::vector<std::pair<Key, Eigen::Index>> keyed(static_cast<std::size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) {
      const Eigen::Vector3d c = (raw.col(i) / options.voxel_m).array().floor();
      keyed[static_cast<std::size_t>(i)] = {
          Key{static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()), static_cast<std::int64_t>(c.z())}, i};
    }
    std::sort(keyed.begin(), keyed.end());
    std::vector<Eigen::Vector3d> sums;
    std::vector<int> counts;
    for (std::size_t k = 0; k < keyed.size(); ++k) {
      if (k == 0 || keyed[k].first != keyed[k - 1].first) {
        sums.emplace_back(Eigen::Vector3d::Zero());
        counts.push_back(0);
      }
      sums.back() += raw.col(keyed[k].second);
      ++counts.back();
      voxel_of[static_cast<std::size_t>(keyed[k].second)] = static_cast<Eigen::Index>(sums.size() - 1);
    }
    centroids.resize(3, static_cast<Eigen::Index>(sums.size()));
    for (std::size_t v = 0; v < sums.size(); ++v) centroids.col(static_cast<Eigen::Index>(v)) = sums[v] / counts[v];
  } else {
    centroids = raw;
    for (Eigen::Index i = 0; i < n; ++i) voxel_of[static_cast<std::size_t>(i)] = i;
  }

  // statistical outlier removal on the centroids (PCL, k-d tree)
  std::vector<char> keep(static_cast<std::size_t>(centroids.cols()), 1);
  if (options.outlier_neighbours > 0 && centroids.cols() > options.outlier_neighbours) {
    auto pcl_cloud = toPcl(centroids);
    pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor(/*extract_removed_indices=*/true);
    sor.setInputCloud(pcl_cloud);
    sor.setMeanK(options.outlier_neighbours);
    sor.setStddevMulThresh(options.outlier_stddev);
    pcl::Indices kept_indices;
    sor.filter(kept_indices);
    std::fill(keep.begin(), keep.end(), 0);
    for (auto i : kept_indices) keep[static_cast<std::size_t>(i)] = 1;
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
  auto cloud = toPcl(points);
  pcl::SACSegmentation<pcl::PointXYZ> seg;
  seg.setOptimizeCoefficients(true);
  seg.setModelType(pcl::SACMODEL_PLANE);
  seg.setMethodType(pcl::SAC_RANSAC);
  seg.setDistanceThreshold(options.plane_threshold_m);
  seg.setMaxIterations(500);
  seg.setInputCloud(cloud);
  pcl::PointIndices indices;
  pcl::ModelCoefficients coefficients;
  seg.segment(indices, coefficients);
  // a plane must carry a real share of the background, not three collinear specks
  const std::size_t min_inliers = std::max<std::size_t>(100, static_cast<std::size_t>(points.cols()) / 20);
  if (coefficients.values.size() != 4 || indices.indices.size() < min_inliers) {
    Diagnostic d = none;
    d.message = "RANSAC found " + std::to_string(indices.indices.size()) + " inliers of " +
                std::to_string(points.cols()) + " background points";
    return Diagnostics{d};
  }
  // least-squares refit on the inliers (in double precision, PCL works in float)
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int i : indices.indices) mean += points.col(i);
  mean /= static_cast<double>(indices.indices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (int i : indices.indices) {
    const Eigen::Vector3d d = points.col(i) - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d normal = eig.eigenvectors().col(0).normalized();
  // the robot and the cameras are on the free side of the table
  if (normal.dot(viewpoint_base - mean) < 0) normal = -normal;
  constraints::Plane plane;
  plane.name = "table";
  plane.normal = normal;
  plane.offset_m = normal.dot(mean);
  if (inliers) *inliers = indices.indices.size();
  return plane;
}

}  // namespace tangent::perception
