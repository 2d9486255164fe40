#pragma once
// The pinhole camera with OpenCV's plumb-bob distortion or its fisheye (Kannala-Brandt,
// equidistant) model, and where it sits in the robot base.
// Camera frame: OpenCV (x right, y down, z forward). Pixel (0, 0) is the centre of the top-left
// pixel, as in OpenCV.

#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>

namespace tangent::calib {

// kPlumbBob: cv::projectPoints' radial-tangential model, coefficients k1, k2, p1, p2, k3.
// kFisheye: cv::fisheye's model, theta_d = theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 +
// k4 theta^8) with theta the angle from the optical axis; coefficients k1, k2, k3, k4 (the fifth
// slot stays zero). ROS and Kalibr call it "equidistant".
enum class DistortionModel { kNone, kPlumbBob, kFisheye };

struct CameraModel {
  std::string name;
  int width = 0;
  int height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  DistortionModel distortion_model = DistortionModel::kNone;
  // plumb bob: k1, k2, p1, p2, k3 (OpenCV order); fisheye: k1, k2, k3, k4, 0; all zero for kNone
  std::array<double, 5> distortion{};
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();

  double fx() const { return K(0, 0); }
  double fy() const { return K(1, 1); }
  double cx() const { return K(0, 2); }
  double cy() const { return K(1, 2); }
  // false for a pinhole: no model, or plumb bob with zero coefficients (a fisheye always bends)
  bool hasDistortion() const;

  // Number of coefficients the model uses: 5, 4 or 0.
  int coefficientCount() const;
  // Empty when valid, else what is wrong (size, focal lengths, finiteness, skew row, a fisheye
  // with a fifth coefficient).
  std::string check() const;

  // camera-frame point -> pixel (applies distortion); nullopt behind the camera (z <= 0)
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const;
  // pixel -> normalised, undistorted image coordinates (x/z, y/z); iterative inversion of the
  // distortion like cv::undistortPoints / cv::fisheye::undistortPoints. A fisheye pixel whose ray
  // is 90 degrees or more off the optical axis has no x/z: both coordinates are NaN.
  Eigen::Vector2d undistortNormalized(const Eigen::Vector2d& pixel) const;
  // pixel + depth along the optical axis (metres) -> camera-frame point
  Eigen::Vector3d unproject(const Eigen::Vector2d& pixel, double depth_m) const;
};

// "none", "plumb_bob", "fisheye"
const char* toString(DistortionModel model);

}  // namespace tangent::calib
