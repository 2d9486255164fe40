// The camera model against OpenCV's own projectPoints / undistortPoints as the reference.
#include "tangent/calib/camera_model.hpp"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <random>

namespace tangent::calib {
namespace {

CameraModel camera(bool distorted) {
  CameraModel c;
  c.width = 1280;
  c.height = 720;
  c.K << 910.5, 0.0, 641.3, 0, 908.2, 359.4, 0, 0, 1;
  if (distorted) {
    c.distortion_model = DistortionModel::kPlumbBob;
    c.distortion = {0.11, -0.23, 0.0012, -0.0009, 0.08};
  }
  return c;
}

TEST(CameraModel, ProjectMatchesOpenCv) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> xy(-0.6, 0.6), z(0.3, 3.0);
  for (bool distorted : {false, true}) {
    const CameraModel cam = camera(distorted);
    cv::Mat K(3, 3, CV_64F), D(1, 5, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) K.at<double>(r, c) = cam.K(r, c);
    for (int i = 0; i < 5; ++i) D.at<double>(i) = cam.distortion[i];
    std::vector<cv::Point3d> pts;
    for (int i = 0; i < 500; ++i) {
      const double d = z(rng);
      pts.emplace_back(xy(rng) * d, xy(rng) * d * 0.6, d);
    }
    std::vector<cv::Point2d> expected;
    cv::projectPoints(pts, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, D, expected);
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const auto px = cam.project({pts[i].x, pts[i].y, pts[i].z});
      ASSERT_TRUE(px);
      EXPECT_NEAR(px->x(), expected[i].x, 1e-9);
      EXPECT_NEAR(px->y(), expected[i].y, 1e-9);
    }
  }
}

TEST(CameraModel, UnprojectInvertsProjectAcrossTheImage) {
  const CameraModel cam = camera(true);
  double worst = 0;
  for (int v = 0; v < cam.height; v += 24) {
    for (int u = 0; u < cam.width; u += 24) {
      const Eigen::Vector2d px(u, v);
      const Eigen::Vector3d p = cam.unproject(px, 1.7);
      EXPECT_DOUBLE_EQ(p.z(), 1.7);
      const auto back = cam.project(p);
      ASSERT_TRUE(back);
      worst = std::max(worst, (*back - px).norm());
    }
  }
  EXPECT_LT(worst, 1e-6) << "pixels";
}

TEST(CameraModel, UndistortAgreesWithOpenCvInTheCentre) {
  // OpenCV stops after a few iterations; near the centre both have converged.
  const CameraModel cam = camera(true);
  cv::Mat K(3, 3, CV_64F), D(1, 5, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = cam.K(r, c);
  for (int i = 0; i < 5; ++i) D.at<double>(i) = cam.distortion[i];
  std::vector<cv::Point2d> px = {{641.3, 359.4}, {700, 400}, {500, 300}, {800, 420}};
  std::vector<cv::Point2d> out;
  cv::undistortPoints(px, out, K, D, cv::noArray(), cv::noArray(),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 100, 1e-15));
  for (std::size_t i = 0; i < px.size(); ++i) {
    const Eigen::Vector2d n = cam.undistortNormalized({px[i].x, px[i].y});
    EXPECT_NEAR(n.x(), out[i].x, 1e-10);
    EXPECT_NEAR(n.y(), out[i].y, 1e-10);
  }
}

TEST(CameraModel, BehindTheCameraDoesNotProject) {
  const CameraModel cam = camera(false);
  EXPECT_FALSE(cam.project({0, 0, 0}));
  EXPECT_FALSE(cam.project({0.1, 0, -1}));
}

TEST(CameraModel, CheckRejectsBadParameters) {
  CameraModel c = camera(true);
  EXPECT_EQ(c.check(), "");
  c.K(0, 0) = std::nan("");
  EXPECT_NE(c.check(), "");
  c = camera(true);
  c.K(1, 1) = -1;
  EXPECT_NE(c.check(), "");
  c = camera(true);
  c.width = 0;
  EXPECT_NE(c.check(), "");
  c = camera(true);
  c.distortion[2] = INFINITY;
  EXPECT_NE(c.check(), "");
  c = camera(true);
  c.K(2, 2) = 2;
  EXPECT_NE(c.check(), "");
}

}  // namespace
}  // namespace tangent::calib
