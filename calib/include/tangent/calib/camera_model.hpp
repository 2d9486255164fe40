#pragma once
// The pinhole camera with OpenCV's plumb-bob distortion, and where it sits in the robot base.
// Camera frame: OpenCV (x right, y down, z forward). Pixel (0, 0) is the centre of the top-left
// pixel, as in OpenCV.

#include <Eigen/Geometry>

#include <array>
#include <optional>
#include <string>

namespace tangent::calib {

enum class DistortionModel { kNone, kPlumbBob };

struct CameraModel {
  std::string name;
  int width = 0;
  int height = 0;
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  DistortionModel distortion_model = DistortionModel::kNone;
  // k1, k2, p1, p2, k3 (OpenCV order); all zero for kNone
  std::array<double, 5> distortion{};
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();

  double fx() const { return K(0, 0); }
  double fy() const { return K(1, 1); }
  double cx() const { return K(0, 2); }
  double cy() const { return K(1, 2); }
  bool hasDistortion() const;

  // Empty when valid, else what is wrong (size, focal lengths, finiteness, skew row).
  std::string check() const;

  // camera-frame point -> pixel (applies distortion); nullopt behind the camera (z <= 0)
  std::optional<Eigen::Vector2d> project(const Eigen::Vector3d& p_camera) const;
  // pixel -> normalised, undistorted image coordinates (x/z, y/z); iterative inversion of the
  // distortion like cv::undistortPoints
  Eigen::Vector2d undistortNormalized(const Eigen::Vector2d& pixel) const;
  // pixel + depth along the optical axis (metres) -> camera-frame point
  Eigen::Vector3d unproject(const Eigen::Vector2d& pixel, double depth_m) const;
};

const char* toString(DistortionModel model);

}  // namespace tangent::calib
