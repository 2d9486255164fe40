#pragma once
// Synthetic views of the inputs that once made the scene pipeline slow (issue #10, part 4), for
// slow_input_benchmark: depth + instance masks from a D435-like 1280x720 camera (fx = fy = 910),
// ray-cast against a floor (z = 0), a wall (y = wall_y) and axis-aligned boxes, with depth noise
// sigma = 0.002 z^2 (about the D435's) from a fixed seed.
//   spread:  three transparent containers, 40 x 600 px masks whose depths are mostly the floor and
//            wall behind them (0.8 to 4 m, a 0.2 x 3.2 x 1.0 m spread per object), with holes and
//            speckle between the container and the background, as a D435 sees glass
//   million: one 0.8 x 0.6 x 0.5 m box filling most of two close views: over a million points
//   flying:  a tabletop view whose depth alternates by 10% from pixel to pixel: every pixel flies
//   whole:   one mask id over the whole image of a room (floor, wall, two boxes)
#include <Eigen/Geometry>

#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../common/look_at.hpp"
#include "tangent/perception/pipeline.hpp"

namespace tangent::bench {

struct SyntheticScene {
  perception::SceneDescription description;
  std::vector<perception::View> views;
};

struct AlignedBox {
  Eigen::Vector3d lo, hi;
  std::uint32_t id;
};

struct Room {
  double wall_y = 4.0;
  std::vector<AlignedBox> boxes;
};

// a D435-like 1280x720 view (fx = fy = 910) at `eye` looking at `target`
inline perception::SceneCamera lookAt(const std::string& name, const Eigen::Vector3d& eye, const Eigen::Vector3d& target) {
  return testing::lookAt(name, eye, target, 1280, 720, 910);
}

// Depth (along the optical axis) and id of the first surface the ray of pixel (u, v) hits.
inline std::pair<double, std::uint32_t> castRay(const perception::SceneCamera& camera, const Room& room, int u, int v) {
  const auto& m = camera.model;
  const Eigen::Vector3d d_camera((u - m.K(0, 2)) / m.K(0, 0), (v - m.K(1, 2)) / m.K(1, 1), 1.0);
  const Eigen::Vector3d d = m.T_base_camera.linear() * d_camera;
  const Eigen::Vector3d o = m.T_base_camera.translation();
  double best = std::numeric_limits<double>::infinity();
  std::uint32_t id = 0;
  if (d.z() < 0) best = std::min(best, -o.z() / d.z());
  if (d.y() > 0) best = std::min(best, (room.wall_y - o.y()) / d.y());
  for (const auto& b : room.boxes) {
    double t0 = 0, t1 = std::numeric_limits<double>::infinity();
    for (int a = 0; a < 3; ++a) {
      if (std::abs(d[a]) < 1e-12) {
        if (o[a] < b.lo[a] || o[a] > b.hi[a]) t0 = t1 + 1;
        continue;
      }
      double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 <= t1 && t0 > 0 && t0 < best) best = t0, id = b.id;
  }
  return {best, id};
}

inline perception::View emptyView(std::size_t camera_index) {
  perception::View v;
  v.camera_index = camera_index;
  v.frame = "000000";
  v.depth.width = v.mask.width = 1280;
  v.depth.height = v.mask.height = 720;
  v.depth.depth_m.assign(1280 * 720, 0.0f);
  v.mask.ids.assign(1280 * 720, 0);
  return v;
}

// Every pixel ray-cast, its id the box it hits (0: floor and wall), noisy depth.
inline perception::View renderRoom(const perception::SceneCamera& camera, std::size_t camera_index, const Room& room,
                                   std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, 1.0);
  perception::View view = emptyView(camera_index);
  for (int v = 0; v < 720; ++v)
    for (int u = 0; u < 1280; ++u) {
      const auto [z, id] = castRay(camera, room, u, v);
      const std::size_t i = static_cast<std::size_t>(v) * 1280 + static_cast<std::size_t>(u);
      if (!std::isfinite(z)) continue;
      view.depth.depth_m[i] = static_cast<float>(z + 0.002 * z * z * noise(*rng));
      view.mask.ids[i] = id;
    }
  return view;
}

inline SyntheticScene oneCamera(const perception::SceneCamera& camera) {
  SyntheticScene s;
  s.description.frame = "base";
  s.description.cameras = {camera};
  s.description.frames = {"000000"};
  s.description.root_dir = "/synthetic";
  return s;
}

// Camera 0.6 m above the floor looking along +y, 15 degrees down; a wall at y = 4 m.
inline perception::SceneCamera roomCamera() {
  return lookAt("room", Eigen::Vector3d(0, 0, 0.6), Eigen::Vector3d(0, 1, 0.6 - std::tan(15 * M_PI / 180)));
}

inline SyntheticScene spreadScene() {
  SyntheticScene s = oneCamera(roomCamera());
  std::mt19937 rng(101);
  const Room room;
  perception::View view = renderRoom(s.description.cameras[0], 0, room, &rng);
  // the containers stand 0.55 m in front of the camera; their masks hold whatever a D435 sees
  // through glass: mostly the floor and wall behind (plain depth), holes, the container's own
  // surface now and then, and speckle anywhere between
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.0);
  const int columns[3] = {300, 620, 940};
  for (int c = 0; c < 3; ++c)
    for (int v = 120; v < 720; ++v)
      for (int u = columns[c]; u < columns[c] + 40; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * 1280 + static_cast<std::size_t>(u);
        view.mask.ids[i] = static_cast<std::uint32_t>(c + 1);
        const double background = view.depth.depth_m[i];
        const double front = 0.55;
        const double r = unit(rng);
        double z = background;
        if (r < 0.55) {
          z = 0.0;
        } else if (r < 0.65) {
          z = front + 0.002 * front * front * noise(rng);
        } else if (r < 0.75) {
          z = front + unit(rng) * (background - front);
        }
        view.depth.depth_m[i] = static_cast<float>(z);
      }
  s.views = {std::move(view)};
  s.description.objects = {{1, "glass_1", perception::ObjectRole::kObstacle, 0.0},
                           {2, "glass_2", perception::ObjectRole::kObstacle, 0.0},
                           {3, "glass_3", perception::ObjectRole::kObstacle, 0.0}};
  return s;
}

inline SyntheticScene millionScene() {
  const AlignedBox box{Eigen::Vector3d(-0.4, 0.3, 0.0), Eigen::Vector3d(0.4, 0.9, 0.5), 1};
  SyntheticScene s;
  s.description.frame = "base";
  s.description.cameras = {lookAt("front", Eigen::Vector3d(0, -0.15, 0.75), Eigen::Vector3d(0, 0.6, 0.25)),
                           lookAt("side", Eigen::Vector3d(0.85, 0.6, 0.75), Eigen::Vector3d(0, 0.6, 0.25))};
  s.description.frames = {"000000"};
  s.description.root_dir = "/synthetic";
  Room room;
  room.boxes = {box};
  std::mt19937 rng(102);
  for (std::size_t c = 0; c < 2; ++c) s.views.push_back(renderRoom(s.description.cameras[c], c, room, &rng));
  s.description.objects = {{1, "big_box", perception::ObjectRole::kObstacle, 0.0}};
  return s;
}

inline SyntheticScene flyingScene() {
  SyntheticScene s =
      oneCamera(lookAt("table", Eigen::Vector3d(0, 0.1, 0.9), Eigen::Vector3d(0, 0.7, 0.0)));
  Room room;
  room.boxes = {{Eigen::Vector3d(-0.15, 0.55, 0.0), Eigen::Vector3d(0.15, 0.85, 0.2), 1}};
  std::mt19937 rng(103);
  perception::View view = renderRoom(s.description.cameras[0], 0, room, &rng);
  // every other pixel (a checkerboard) 10% deeper: a jump above 1 cm + 2% of z to every neighbour
  for (int v = 0; v < 720; ++v)
    for (int u = 0; u < 1280; ++u)
      if ((u + v) % 2) view.depth.depth_m[static_cast<std::size_t>(v) * 1280 + static_cast<std::size_t>(u)] *= 1.1f;
  s.views = {std::move(view)};
  s.description.objects = {{1, "box", perception::ObjectRole::kObstacle, 0.0}};
  return s;
}

inline SyntheticScene wholeImageScene() {
  SyntheticScene s = oneCamera(roomCamera());
  Room room;
  room.boxes = {{Eigen::Vector3d(-0.5, 1.2, 0.0), Eigen::Vector3d(-0.1, 1.6, 0.4), 2},
                {Eigen::Vector3d(0.3, 2.0, 0.0), Eigen::Vector3d(0.9, 2.5, 0.7), 3}};
  std::mt19937 rng(104);
  perception::View view = renderRoom(s.description.cameras[0], 0, room, &rng);
  for (auto& id : view.mask.ids) id = 1;  // one mask over everything
  s.views = {std::move(view)};
  s.description.objects = {{1, "everything", perception::ObjectRole::kObstacle, 0.0}};
  return s;
}

}  // namespace tangent::bench
