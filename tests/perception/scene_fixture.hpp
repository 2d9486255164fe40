#pragma once
// Small synthetic scenes for the perception tests: one camera 1 m above a table, blocks in its mask.
#include <Eigen/Geometry>

#include "tangent/perception/pipeline.hpp"

namespace tangent::perception::test {

// A camera 1 m above a table (z = 0 in the base frame), looking straight down.
inline SceneCamera downCamera(int width = 160, int height = 120) {
  SceneCamera c;
  c.model.name = "down";
  c.model.width = width;
  c.model.height = height;
  c.model.K << 150, 0, width / 2.0 - 0.5, 0, 150, height / 2.0 - 0.5, 0, 0, 1;
  // camera z (forward) = base -z, camera x = base x, camera y = base -y
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  c.model.T_base_camera = Eigen::Isometry3d::Identity();
  c.model.T_base_camera.linear() = R;
  c.model.T_base_camera.translation() = Eigen::Vector3d(0, 0, 1.0);
  return c;
}

// Table at depth 1 m everywhere; a square block of id 1 whose top is `top_m` above the table,
// covering pixels [u0, u1) x [v0, v1).
inline View blockView(const SceneCamera& cam, int u0, int u1, int v0, int v1, double top_m) {
  View v;
  v.depth.width = v.mask.width = cam.model.width;
  v.depth.height = v.mask.height = cam.model.height;
  v.depth.depth_m.assign(static_cast<std::size_t>(cam.model.width * cam.model.height), 1.0f);
  v.mask.ids.assign(v.depth.depth_m.size(), 0);
  for (int y = v0; y < v1; ++y)
    for (int x = u0; x < u1; ++x) {
      v.depth.depth_m[static_cast<std::size_t>(y * cam.model.width + x)] = static_cast<float>(1.0 - top_m);
      v.mask.ids[static_cast<std::size_t>(y * cam.model.width + x)] = 1;
    }
  return v;
}

inline SceneDescription oneCameraScene() {
  SceneDescription s;
  s.cameras.push_back(downCamera());
  s.frames = {"000000"};
  s.root_dir = "/virtual";
  return s;
}

}  // namespace tangent::perception::test
