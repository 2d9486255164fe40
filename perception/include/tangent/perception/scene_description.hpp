#pragma once
// What a scene folder says (perception/README.md#scene-description): cameras, frames and object roles.
// Nothing here is computed from images; this is the input contract of the pipeline.

#include <cstdint>
#include <string>
#include <vector>

#include "tangent/calib/camera_model.hpp"
#include "tangent/core/diagnostic.hpp"

namespace tangent::perception {

enum class ObjectRole { kObstacle, kTarget, kIgnore };
const char* toString(ObjectRole role);

struct SceneObject {
  long long id = 0;  // instance id in the masks (0 is background)
  std::string name;
  ObjectRole role = ObjectRole::kObstacle;
  double margin_m = 0.0;  // added to every side of the fitted box
};

// Where a camera's image files live, relative to SceneDescription::root_dir.
enum class ImageLayout {
  kSceneFolder,  // perception/README.md#scene-folder: <camera>/depth|masks|rgb/<frame>...
  kBop,          // a BOP scene: depth/<im:06d>, mask_visib/<im:06d>_<gt:06d>, rgb/ or gray/
};

// The one frame name of a BOP scene: each BOP image is its own camera, all taken "at once".
inline constexpr const char* kBopFrame = "bop";

struct SceneCamera {
  calib::CameraModel model;  // name, size, K, distortion, T_base_camera
  double depth_scale_m = 0.001;  // metres per depth unit of the uint16 PNGs
  std::string intrinsics_file;  // as written; empty when K is inline
  ImageLayout layout = ImageLayout::kSceneFolder;
  // kBop only: the image id (file stem <bop_image_id:06d>) and, per scene_gt.json instance in
  // order, the id its mask_visib/<im>_<gt>.png pixels get in the InstanceMask
  int bop_image_id = -1;
  std::vector<std::uint32_t> bop_instance_ids;
};

struct SceneDescription {
  std::string frame = "base";
  std::vector<SceneCamera> cameras;
  std::vector<std::string> frames;
  std::vector<SceneObject> objects;
  std::string root_dir;  // folder holding scene.yaml; camera folders are relative to it
  // Capture times from the optional timestamps file (`timestamps:`, relative to root_dir;
  // perception/README.md#timestamps): stamps_s[frame][camera] in seconds on the recording's
  // clock, strictly increasing over `frames` for each camera. Both empty when the scene has none
  // (all cameras of a frame taken at once, at no particular time).
  std::string timestamps_file;
  std::vector<std::vector<double>> stamps_s;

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
// scene.yaml at `path`, and the timestamps file beside it when the scene has stamps
Diagnostics saveSceneDescription(const SceneDescription& scene, const std::string& path);

// The timestamps file of `scene` (its cameras and frames name the rows): stamps_s[frame][camera],
// or every problem as FILE:LINE:COLUMN: column: what is wrong.
Result<std::vector<std::vector<double>>> parseTimestamps(const std::string& text, const std::string& filename,
                                                         const SceneDescription& scene);
std::string writeTimestamps(const SceneDescription& scene);

}  // namespace tangent::perception
