#pragma once
// A pinhole camera at `eye` looking at `target` with base z up and OpenCV axes (x right, y down,
// z forward), for the tests and benchmarks that ray-cast their own scenes.
#include <Eigen/Geometry>

#include <string>

#include "tangent/perception/scene_description.hpp"

namespace tangent::testing {

inline perception::SceneCamera lookAt(const std::string& name, const Eigen::Vector3d& eye, const Eigen::Vector3d& target,
                                      int width, int height, double f) {
  perception::SceneCamera c;
  c.model.name = name;
  c.model.width = width;
  c.model.height = height;
  c.model.K << f, 0, width / 2.0 - 0.5, 0, f, height / 2.0 - 0.5, 0, 0, 1;
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d y = z.cross(x);
  c.model.T_base_camera = Eigen::Isometry3d::Identity();
  c.model.T_base_camera.linear() << x, y, z;
  c.model.T_base_camera.translation() = eye;
  return c;
}

}  // namespace tangent::testing
