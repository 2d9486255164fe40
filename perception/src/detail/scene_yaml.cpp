#include "detail/scene_yaml.hpp"

#include <vector>

#include "tangent/core/yaml_writer.hpp"

namespace tangent::perception {

using tangent::detail::YamlNode;
using tangent::detail::YamlReader;

void readSceneObjectKeys(YamlReader& r, const YamlNode& n, SceneObject* o) {
  const YamlNode id = r.required(n, "id");
  if (auto v = r.integer(id)) {
    if (*v < 1 || *v > 65535) {
      r.error(id, "must be between 1 and 65535 (0 is the background), got " + std::to_string(*v));
    } else {
      o->id = *v;
    }
  }
  if (auto name = r.optional(n, "name"); name.present()) {
    if (auto v = r.string(name)) o->name = *v;
  } else {
    o->name = "obj_" + std::to_string(o->id);
  }
  if (auto role = r.optional(n, "role"); role.present()) {
    if (auto v = r.string(role)) {
      if (*v == "obstacle") {
        o->role = ObjectRole::kObstacle;
      } else if (*v == "target") {
        o->role = ObjectRole::kTarget;
      } else if (*v == "ignore") {
        o->role = ObjectRole::kIgnore;
      } else {
        r.error(role, "unknown role '" + *v + "' (expected obstacle, target or ignore)");
      }
    }
  }
  if (auto m = r.optional(n, "margin"); m.present()) {
    if (auto v = r.nonNegative(m)) o->margin_m = *v;
  }
}

bool readCameraDistortion(YamlReader& r, const YamlNode& n, calib::CameraModel* cam) {
  if (!r.expectMap(n)) return false;
  const YamlNode model = r.required(n, "model");
  auto m = r.string(model);
  if (!m) return false;
  if (*m == "none") {
    cam->distortion_model = calib::DistortionModel::kNone;
    cam->distortion = {};
    return true;
  }
  const bool fisheye = *m == "fisheye" || *m == "equidistant";
  if (!fisheye && *m != "plumb_bob") {
    r.error(model, "unknown distortion model '" + *m + "' (expected plumb_bob, fisheye or none)");
    return false;
  }
  const YamlNode coeffs = r.required(n, "coeffs");
  // plumb bob: k3 may be omitted (OpenCV's four-coefficient form); fisheye: always four
  const bool four = fisheye || (coeffs.present() && coeffs.node.IsSequence() && coeffs.node.size() == 4);
  auto c = r.numbers(coeffs, four ? 4 : 5);
  if (!c) return false;
  cam->distortion = {(*c)[0], (*c)[1], (*c)[2], (*c)[3], four ? 0.0 : (*c)[4]};
  cam->distortion_model = fisheye ? calib::DistortionModel::kFisheye : calib::DistortionModel::kPlumbBob;
  return true;
}

std::string cameraDistortionYaml(const calib::CameraModel& cam) {
  const int n = cam.coefficientCount();
  if (n == 0) return {};
  return std::string("{model: ") + calib::toString(cam.distortion_model) + ", coeffs: " +
         tangent::detail::yamlList(std::vector<double>(cam.distortion.begin(), cam.distortion.begin() + n)) + "}";
}

}  // namespace tangent::perception
