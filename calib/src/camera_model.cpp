#include "tangent/calib/camera_model.hpp"

#include <cmath>

namespace tangent::calib {

const char* toString(DistortionModel model) {
  return model == DistortionModel::kPlumbBob ? "plumb_bob" : "none";
}

bool CameraModel::hasDistortion() const {
  if (distortion_model == DistortionModel::kNone) return false;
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
}  // namespace

std::optional<Eigen::Vector2d> CameraModel::project(const Eigen::Vector3d& p_camera) const {
  if (!(p_camera.z() > 0)) return std::nullopt;
  Eigen::Vector2d xy(p_camera.x() / p_camera.z(), p_camera.y() / p_camera.z());
  if (hasDistortion()) xy = distort(distortion, xy);
  return Eigen::Vector2d(fx() * xy.x() + K(0, 1) * xy.y() + cx(), fy() * xy.y() + cy());
}

Eigen::Vector2d CameraModel::undistortNormalized(const Eigen::Vector2d& pixel) const {
  const double yd = (pixel.y() - cy()) / fy();
  const double xd = (pixel.x() - cx() - K(0, 1) * yd) / fx();
  if (!hasDistortion()) return {xd, yd};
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
