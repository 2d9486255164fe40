#include "tangent/calib/camera_model.hpp"

#include <algorithm>
#include <cmath>

namespace tangent::calib {

const char* toString(DistortionModel model) {
  switch (model) {
    case DistortionModel::kPlumbBob: return "plumb_bob";
    case DistortionModel::kFisheye: return "fisheye";
    case DistortionModel::kNone: break;
  }
  return "none";
}

int CameraModel::coefficientCount() const {
  switch (distortion_model) {
    case DistortionModel::kPlumbBob: return 5;
    case DistortionModel::kFisheye: return 4;
    case DistortionModel::kNone: break;
  }
  return 0;
}

bool CameraModel::hasDistortion() const {
  if (distortion_model == DistortionModel::kNone) return false;
  // the equidistant projection with zero coefficients is still not a pinhole
  if (distortion_model == DistortionModel::kFisheye) return true;
  for (double d : distortion)
    if (d != 0) return true;
  return false;
}

std::string CameraModel::check() const {
  if (width <= 0 || height <= 0)
    return "image size must be positive, got " + std::to_string(width) + "x" + std::to_string(height);
  if (!K.allFinite()) return "K has a non-finite entry";
  if (!(fx() > 0) || !(fy() > 0)) return "focal lengths fx, fy must be > 0";
  if (K(1, 0) != 0 || K(2, 0) != 0 || K(2, 1) != 0 || K(2, 2) != 1)
    return "K must have the form [fx, s, cx; 0, fy, cy; 0, 0, 1]";
  for (double d : distortion)
    if (!std::isfinite(d)) return "distortion has a non-finite coefficient";
  if (distortion_model == DistortionModel::kFisheye && distortion[4] != 0)
    return "the fisheye model has four coefficients (k1, k2, k3, k4); the fifth must be 0";
  if (!T_base_camera.matrix().allFinite()) return "T_base_camera has a non-finite entry";
  return {};
}

namespace {
// plumb-bob (Brown-Conrady) applied to normalised coordinates, OpenCV's formula
Eigen::Vector2d distort(const std::array<double, 5>& d, const Eigen::Vector2d& xy) {
  const double x = xy.x(), y = xy.y();
  const double r2 = x * x + y * y;
  const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
  const double dx = 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
  const double dy = d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
  return {x * radial + dx, y * radial + dy};
}

// theta (1 + k1 theta^2 + k2 theta^4 + k3 theta^6 + k4 theta^8), cv::fisheye's polynomial
double fisheyeTheta(const std::array<double, 5>& k, double theta) {
  const double t2 = theta * theta;
  return theta * (1 + t2 * (k[0] + t2 * (k[1] + t2 * (k[2] + t2 * k[3]))));
}

Eigen::Vector2d distortFisheye(const std::array<double, 5>& k, const Eigen::Vector2d& xy) {
  const double r = xy.norm();
  // on the axis theta_d / r -> 1
  if (r < 1e-12) return xy;
  return xy * (fisheyeTheta(k, std::atan(r)) / r);
}

// the angle whose distorted angle is theta_d: Newton from theta = theta_d, run to convergence
// (cv::fisheye::undistortPoints stops after 10 steps). NaN when it does not converge, which
// happens only where the polynomial is no longer monotonic, i.e. outside the calibrated field.
double undistortFisheyeAngle(const std::array<double, 5>& k, double theta_d) {
  double theta = theta_d;
  for (int it = 0; it < 50; ++it) {
    const double t2 = theta * theta;
    const double slope = 1 + t2 * (3 * k[0] + t2 * (5 * k[1] + t2 * (7 * k[2] + t2 * 9 * k[3])));
    if (!(std::abs(slope) > 1e-12)) break;
    const double step = (fisheyeTheta(k, theta) - theta_d) / slope;
    theta -= step;
    if (!std::isfinite(theta)) break;
    if (std::abs(step) < 1e-15 * std::max(1.0, theta)) return theta;
  }
  // accept a last step at rounding level, refuse anything else
  return std::abs(fisheyeTheta(k, theta) - theta_d) < 1e-12 ? theta : std::nan("");
}
}  // namespace

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_camera) const {
  if (!(p_camera.z() > 0)) return std::nullopt;
  Eigen::Vector2d xy(p_camera.x() / p_camera.z(), p_camera.y() / p_camera.z());
  if (hasDistortion())
    xy = distortion_model == DistortionModel::kFisheye ? distortFisheye(distortion, xy) : distort(distortion, xy);
  return Eigen::Vector2d(fx() * xy.x() + K(0, 1) * xy.y() + cx(), fy() * xy.y() + cy());
}

Eigen::Vector2d CameraModel::undistortNormalized(const Eigen::Vector2d& pixel) const {
  const double yd = (pixel.y() - cy()) / fy();
  const double xd = (pixel.x() - cx() - K(0, 1) * yd) / fx();
  if (!hasDistortion()) return {xd, yd};
  if (distortion_model == DistortionModel::kFisheye) {
    const double theta_d = std::hypot(xd, yd);
    if (theta_d < 1e-12) return {xd, yd};
    const double theta = undistortFisheyeAngle(distortion, theta_d);
    // a ray at 90 degrees or more has no point on the z = 1 plane
    if (!(theta >= 0 && theta < M_PI / 2 - 1e-9)) return {std::nan(""), std::nan("")};
    const double scale = std::tan(theta) / theta_d;
    return {xd * scale, yd * scale};
  }
  // Fixed-point iteration as in cv::undistortPoints, but run to convergence: OpenCV's default
  // of 5 iterations leaves visible error in the image corners of wide lenses.
  const auto& d = distortion;
  double x = xd, y = yd;
  for (int it = 0; it < 50; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1 + r2 * (d[0] + r2 * (d[1] + r2 * d[4]));
    const double dx = 2 * d[2] * x * y + d[3] * (r2 + 2 * x * x);
    const double dy = d[2] * (r2 + 2 * y * y) + 2 * d[3] * x * y;
    const double nx = (xd - dx) / radial, ny = (yd - dy) / radial;
    const double step = std::abs(nx - x) + std::abs(ny - y);
    x = nx;
    y = ny;
    if (step < 1e-14) break;
  }
  return {x, y};
}

Eigen::Vector3d CameraModel::unproject(const Eigen::Vector2d& pixel, double depth_m) const {
  const Eigen::Vector2d xy = undistortNormalized(pixel);
  return {xy.x() * depth_m, xy.y() * depth_m, depth_m};
}

}  // namespace tangent::calib
