// The camera model against OpenCV's own projectPoints / undistortPoints as the reference.
#include "tangent/calib/camera_model.hpp"

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include <cmath>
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

CameraModel fisheye() {
  CameraModel c;
  c.width = 848;
  c.height = 800;
  c.K << 286.2, 0.4, 421.6, 0, 286.4, 399.3, 0, 0, 1;  // with skew, to check alpha = s / fx
  c.distortion_model = DistortionModel::kFisheye;
  c.distortion = {-0.0081, 0.0452, -0.0418, 0.0079, 0.0};
  return c;
}

cv::Mat cvK(const CameraModel& cam) {
  cv::Mat K(3, 3, CV_64F);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) K.at<double>(r, c) = cam.K(r, c);
  return K;
}

TEST(CameraModel, FisheyeProjectMatchesOpenCv) {
  const CameraModel cam = fisheye();
  const cv::Mat D = (cv::Mat_<double>(1, 4) << cam.distortion[0], cam.distortion[1], cam.distortion[2], cam.distortion[3]);
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> angle(0, 80 * M_PI / 180), phi(0, 2 * M_PI), dist(0.2, 4.0);
  std::vector<cv::Point3d> pts;
  for (int i = 0; i < 500; ++i) {
    const double t = angle(rng), p = phi(rng), d = dist(rng);
    pts.emplace_back(d * std::sin(t) * std::cos(p), d * std::sin(t) * std::sin(p), d * std::cos(t));
  }
  pts.emplace_back(0, 0, 1.0);  // on the axis, where theta_d / r is a limit
  std::vector<cv::Point2d> expected;
  cv::fisheye::projectPoints(pts, expected, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), cvK(cam), D,
                             cam.K(0, 1) / cam.fx());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto px = cam.project({pts[i].x, pts[i].y, pts[i].z});
    ASSERT_TRUE(px);
    EXPECT_NEAR(px->x(), expected[i].x, 1e-8);
    EXPECT_NEAR(px->y(), expected[i].y, 1e-8);
  }
}

TEST(CameraModel, FisheyeUndistortMatchesOpenCvAndInvertsProject) {
  CameraModel cam = fisheye();
  cam.K(0, 1) = 0;  // cv::fisheye::undistortPoints ignores the skew that projectPoints applies
  const cv::Mat D = (cv::Mat_<double>(1, 4) << cam.distortion[0], cam.distortion[1], cam.distortion[2], cam.distortion[3]);
  std::vector<cv::Point2d> px;
  for (int v = 0; v < cam.height; v += 40)
    for (int u = 0; u < cam.width; u += 40) px.emplace_back(u, v);
  std::vector<cv::Point2d> out;
  cv::fisheye::undistortPoints(px, out, cvK(cam), D);
  // this lens sees beyond 90 degrees in the image corners: those pixels have no z = 1 point, and
  // they must all lie outside the image radius of a ray at 89.9 degrees
  const auto at_89 = cam.project({std::tan(89.9 * M_PI / 180), 0.0, 1.0});
  ASSERT_TRUE(at_89);
  const double r_89 = at_89->x() - cam.cx();
  double worst_cv = 0, worst_back = 0;
  int compared = 0, beyond = 0;
  for (std::size_t i = 0; i < px.size(); ++i) {
    const Eigen::Vector2d n = cam.undistortNormalized({px[i].x, px[i].y});
    if (!n.allFinite()) {
      // normalised radius of the pixel (skew is tiny): beyond the 89.9 degree circle
      EXPECT_GT(std::hypot((px[i].x - cam.cx()) / cam.fx(), (px[i].y - cam.cy()) / cam.fy()) * cam.fx(), 0.99 * r_89);
      ++beyond;
      continue;
    }
    // OpenCV stops after 10 Newton steps; compare where the angle is moderate (both converged)
    if (std::atan(n.norm()) < 60 * M_PI / 180) {
      worst_cv = std::max(worst_cv, (n - Eigen::Vector2d(out[i].x, out[i].y)).norm());
      ++compared;
    }
    const auto back = cam.project({n.x(), n.y(), 1.0});
    ASSERT_TRUE(back);
    worst_back = std::max(worst_back, (*back - Eigen::Vector2d(px[i].x, px[i].y)).norm());
  }
  EXPECT_GT(compared, 100);
  EXPECT_GT(beyond, 0);
  EXPECT_LT(beyond, static_cast<int>(px.size()) / 3);
  EXPECT_LT(worst_cv, 1e-9);
  EXPECT_LT(worst_back, 1e-8) << "pixels";
}

TEST(CameraModel, FisheyeWithZeroCoefficientsIsEquidistantNotPinhole) {
  CameraModel cam = fisheye();
  cam.K(0, 1) = 0;
  cam.distortion = {};
  EXPECT_TRUE(cam.hasDistortion());
  // equidistant: the image radius is f * theta
  const double theta = 1.0;
  const auto px = cam.project({std::tan(theta), 0.0, 1.0});
  ASSERT_TRUE(px);
  EXPECT_NEAR(px->x() - cam.cx(), cam.fx() * theta, 1e-9);
}

TEST(CameraModel, FisheyeRaysAtOrBeyondNinetyDegreesHaveNoPlanePoint) {
  CameraModel cam = fisheye();
  cam.K(0, 1) = 0;
  cam.distortion = {};  // radius = f theta: 90 degrees is at f * pi / 2 from the centre
  const Eigen::Vector2d at_90(cam.cx() + cam.fx() * M_PI / 2 + 1, cam.cy());
  EXPECT_FALSE(cam.undistortNormalized(at_90).allFinite());
  EXPECT_FALSE(cam.unproject(at_90, 1.0).allFinite());
  const Eigen::Vector2d inside(cam.cx() + cam.fx() * 1.2, cam.cy());
  EXPECT_NEAR(std::atan(cam.undistortNormalized(inside).norm()), 1.2, 1e-12);
}

TEST(CameraModel, FisheyeCheckRefusesAFifthCoefficient) {
  CameraModel cam = fisheye();
  EXPECT_EQ(cam.check(), "");
  EXPECT_EQ(cam.coefficientCount(), 4);
  cam.distortion[4] = 0.1;
  EXPECT_NE(cam.check().find("four coefficients"), std::string::npos) << cam.check();
  EXPECT_STREQ(toString(DistortionModel::kFisheye), "fisheye");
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
