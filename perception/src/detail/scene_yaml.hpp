#pragma once
// Internal to perception/src and the renderer (tools/render), never installed: the pieces of
// scene.yaml that render specs share, read by one function each so the two files cannot drift.
//
// The `distortion:` map of a camera in scene.yaml and in render specs (perception/README.md#distortion):
//   {model: none}
//   {model: plumb_bob, coeffs: [k1, k2, p1, p2, k3]}   (k3 may be left out: four numbers)
//   {model: fisheye, coeffs: [k1, k2, k3, k4]}         ("equidistant" is read as fisheye)
// (Kept out of a detail namespace so it does not hide tangent::detail.)

#include <string>

#include "tangent/calib/camera_model.hpp"
#include "tangent/core/yaml_reader.hpp"
#include "tangent/perception/scene_description.hpp"

namespace tangent::perception {

// Sets cam's distortion model and coefficients; reports problems on `r` and returns false.
bool readCameraDistortion(tangent::detail::YamlReader& r, const tangent::detail::YamlNode& n, calib::CameraModel* cam);

// The keys an object entry has in both files: id (1..65535), name (default obj_<id>), role
// (obstacle | target | ignore) and margin (m, >= 0). Problems are reported on `r`; `n` must be a map.
void readSceneObjectKeys(tangent::detail::YamlReader& r, const tangent::detail::YamlNode& n, SceneObject* o);

// The flow-style map for `cam`, e.g. "{model: fisheye, coeffs: [...]}"; empty for no distortion.
std::string cameraDistortionYaml(const calib::CameraModel& cam);

}  // namespace tangent::perception
