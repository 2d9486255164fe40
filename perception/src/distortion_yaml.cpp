#include "tangent/perception/detail/distortion_yaml.hpp"

#include <vector>

#include "tangent/constraints/detail/yaml_writer.hpp"

namespace tangent::perception {

using tangent::detail::YamlNode;
using tangent::detail::YamlReader;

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
