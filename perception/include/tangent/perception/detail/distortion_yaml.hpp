#pragma once
// The `distortion:` map of a camera in scene.yaml and in render specs (formats.md):
//   {model: none}
//   {model: plumb_bob, coeffs: [k1, k2, p1, p2, k3]}   (k3 may be left out: four numbers)
//   {model: fisheye, coeffs: [k1, k2, k3, k4]}         ("equidistant" is read as fisheye)
// One reader and one writer, so the two files cannot drift apart. (Internal: not part of the
// stable API, hence detail/; kept out of a detail namespace so it does not hide tangent::detail.)

#include <string>

#include "tangent/calib/camera_model.hpp"
#include "tangent/constraints/detail/yaml_reader.hpp"

namespace tangent::perception {

// Sets cam's distortion model and coefficients; reports problems on `r` and returns false.
bool readCameraDistortion(tangent::detail::YamlReader& r, const tangent::detail::YamlNode& n, calib::CameraModel* cam);

// The flow-style map for `cam`, e.g. "{model: fisheye, coeffs: [...]}"; empty for no distortion.
std::string cameraDistortionYaml(const calib::CameraModel& cam);

}  // namespace tangent::perception
