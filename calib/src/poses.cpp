#include "tangent/calib/poses.hpp"

#include <yaml-cpp/yaml.h>

#include <set>

#include "detail/yaml_util.hpp"
#include "tangent/core/yaml_writer.hpp"

namespace tangent::calib {

Result<std::vector<RobotPose>> parsePoses(const std::string& text, const std::string& filename) {
  using detail::YamlNode;
  Diagnostics errors;
  detail::YamlReader r(filename, &errors);
  const auto root = r.parse(text);
  if (!root) return errors;
  r.header(*root, "tangent/poses", 1);
  std::vector<RobotPose> out;
  const YamlNode list = r.required(*root, "poses");
  if (!list.node.IsDefined()) return errors;  // reported by required()
  if (!list.node.IsSequence()) {
    r.error(list, "expected a list of {image, T_base_gripper}");
    return errors;
  }
  if (list.node.size() == 0) r.error(list, "is empty");
  std::set<std::string> seen;
  for (const YamlNode& e : r.items(list)) {
    if (!e.node.IsMap()) {
      r.error(e, "expected {image: NAME, T_base_gripper: 4x4}");
      continue;
    }
    r.expectMap(e);  // duplicate keys
    RobotPose p;
    const YamlNode image = r.required(e, "image");
    if (const auto name = r.string(image)) {
      p.image = *name;
      if (p.image.find('/') != std::string::npos)
        r.error(image, "must be a file name inside the image folder");
      else if (!seen.insert(p.image).second)
        r.error(image, "image '" + p.image + "' is listed twice");
    }
    if (const auto T = r.transform(r.required(e, "T_base_gripper"))) p.T_base_gripper = *T;
    p.line = e.node.Mark().line + 1;
    p.column = e.node.Mark().column + 1;
    out.push_back(std::move(p));
  }
  if (!errors.empty()) return errors;
  return out;
}

Result<std::vector<RobotPose>> readPoses(const std::string& path) { return tangent::detail::parseFile(path, parsePoses); }

std::string writePoses(const std::vector<RobotPose>& poses) {
  std::string out = "format: tangent/poses\nversion: 1\nposes:\n";
  for (const auto& p : poses) {
    YAML::Emitter name;
    name << YAML::DoubleQuoted << p.image;
    out += "  - image: " + std::string(name.c_str()) +
           "\n    T_base_gripper: " + tangent::detail::yamlMatrix(p.T_base_gripper.matrix()) + "\n";
  }
  return out;
}

}  // namespace tangent::calib
