#pragma once
// The table-top scenes of the manipulation tasks in MuJoCo (tools/eval/README.md#table-top-manipulation):
// the FR3 from its URDF with its real collision meshes, a table, a bin to place into, the target
// and obstacles, composed as MJCF text per episode.
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::eval {

// The robot part of the scene: the URDF read by MuJoCo (visual meshes dropped, package:// paths
// resolved) and saved back as MJCF, split into its assets and its body tree.
struct RobotMjcf {
  std::string mesh_dir;  // absolute, with every collision mesh under a unique file name
  std::string assets;    // the <asset> children
  std::string bodies;    // the <worldbody> children
};
// `package_root` is the folder that package://franka_description/ stands for; `work_dir` a
// folder for the converted files. Not thread-safe (MuJoCo's last-loaded XML is global): call once.
Result<RobotMjcf> convertUrdf(const std::string& urdf, const std::string& package_root, const std::string& work_dir);

enum class ObjectShape { kBox, kCylinder, kSphere };

// One free object on the table (or the bin, fixed). Sizes: box full edges; cylinder (radius,
// height); sphere radius.
struct SceneObject {
  std::string name, kind;        // kind: "fruit", "ball", "mug", "bottle", "carton", "book", "box", ...
  ObjectShape shape = ObjectShape::kBox;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();  // its centre
  double mass_kg = 0.1;
  bool obstacle = true;          // counts for safety (the target and the bin do not)
  std::array<std::uint8_t, 3> rgb{200, 200, 200};
  // the radius of its footprint on the table (for placement without overlap)
  double footprint() const;
  double height() const;  // extent along z when standing
};

struct PickScene {
  std::string task, scenario;  // scenario: "none", "level-1", "level-2"
  SceneObject target;
  std::vector<SceneObject> obstacles;  // obstacles first, then distractors (all obstacle = true)
  int placed_obstacles = 0;            // how many of `obstacles` the scenario placed on purpose
  Eigen::Vector2d bin_xy = Eigen::Vector2d(0.45, -0.3);
  double bin_inner_m = 0.16, bin_wall_m = 0.07;
};

// The scene of one episode: the task's target, its scenario's obstacles (SafeLIBERO: Level I
// close to the target, Level II further away but across the path to the bin) and distractors,
// randomised by `rng`.
PickScene drawScene(const std::string& task, const std::string& scenario, std::mt19937_64& rng);
// The scenarios a task runs: {"none"} for pick-fruit-easy, {"level-1", "level-2"} otherwise.
std::vector<std::string> scenarios(const std::string& task);
bool isManipulationTask(const std::string& task);

// The whole MJCF document for `scene` with the robot at the base frame's origin, the table top at z = 0.
std::string sceneMjcf(const RobotMjcf& robot, const PickScene& scene);

}  // namespace tangent::eval
