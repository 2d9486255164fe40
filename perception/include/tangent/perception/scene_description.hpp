#pragma once
// What a scene folder says (formats.md, "Scene folder"): cameras, frames and object roles.
// Nothing here is computed from images; this is the input contract of the pipeline.

#include <string>
#include <vector>

#include "tangent/calib/camera_model.hpp"
#include "tangent/constraints/diagnostic.hpp"

namespace tangent::perception {

enum class ObjectRole { kObstacle, kTarget, kIgnore };
const char* toString(ObjectRole role);

struct SceneObject {
  long long id = 0;  // instance id in the masks (0 is background)
  std::string name;
  ObjectRole role = ObjectRole::kObstacle;
  double margin_m = 0.0;  // added to every side of the fitted box
};

struct SceneCamera {
  calib::CameraModel model;  // name, size, K, distortion, T_base_camera
  double depth_scale_m = 0.001;  // metres per depth unit of the uint16 PNGs
  std::string intrinsics_file;  // as written; empty when K is inline
};

struct SceneDescription {
  std::string frame = "base";
  std::vector<SceneCamera> cameras;
  std::vector<std::string> frames;
  std::vector<SceneObject> objects;
  std::string root_dir;  // folder holding scene.yaml; camera folders are relative to it

  // the declared object, or nullptr (unknown ids are obstacles)
  const SceneObject* findObject(long long id) const;
  ObjectRole role(long long id) const;
};

inline constexpr const char* kSceneFormat = "tangent/scene";
inline constexpr int kSceneVersion = 1;

// `filename`'s folder is the scene root; intrinsics files are read relative to it.
Result<SceneDescription> parseSceneDescription(const std::string& text, const std::string& filename);
// `path` is scene.yaml or the scene folder holding it.
Result<SceneDescription> readSceneDescription(const std::string& path);
std::string writeSceneDescription(const SceneDescription& scene);
Diagnostics saveSceneDescription(const SceneDescription& scene, const std::string& path);

}  // namespace tangent::perception
