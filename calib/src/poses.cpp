#include "tangent/calib/poses.hpp"

#include <set>

#include "detail/yaml_util.hpp"

namespace tangent::calib {

std::variant<std::vector<RobotPose>, FileError> parsePoses(const std::string& text, const std::string& filename) {
  using namespace detail;
  return parseWith<std::vector<RobotPose>>(text, filename, [&](const YAML::Node& root) {
    checkHeader(root, "tangent/poses");
    const YAML::Node list = need(root, "poses");
    if (!list.IsSequence()) fail(list, "poses", "expected a list of {image, T_base_gripper}");
    if (list.size() == 0) fail(list, "poses", "is empty");
    std::vector<RobotPose> out;
    std::set<std::string> seen;
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string key = "poses[" + std::to_string(i) + "]";
      const YAML::Node e = list[i];
      if (!e.IsMap()) fail(e, key, "expected {image: NAME, T_base_gripper: 4x4}");
      RobotPose p;
      const YAML::Node image = e["image"];
      if (!image.IsDefined()) fail(e, key + ".image", "missing required key");
      p.image = scalar(image, key + ".image");
      if (p.image.find('/') != std::string::npos) fail(image, key + ".image", "must be a file name inside the image folder");
      if (!seen.insert(p.image).second) fail(image, key + ".image", "image '" + p.image + "' is listed twice");
      const YAML::Node T = e["T_base_gripper"];
      if (!T.IsDefined()) fail(e, key + ".T_base_gripper", "missing required key");
      p.T_base_gripper = transform(T, key + ".T_base_gripper");
      p.line = e.Mark().line + 1;
      p.column = e.Mark().column + 1;
      out.push_back(std::move(p));
    }
    return out;
  });
}

std::variant<std::vector<RobotPose>, FileError> readPoses(const std::string& path) {
  auto text = detail::readFile(path);
  if (auto* e = std::get_if<FileError>(&text)) return *e;
  return parsePoses(std::get<std::string>(text), path);
}

std::string writePoses(const std::vector<RobotPose>& poses) {
  std::string out = "format: tangent/poses\nversion: 1\nposes:\n";
  for (const auto& p : poses) {
    YAML::Emitter name;
    name << YAML::DoubleQuoted << p.image;
    out += "  - image: " + std::string(name.c_str()) + "\n    T_base_gripper: " + detail::matrixText(p.T_base_gripper.matrix()) + "\n";
  }
  return out;
}

}  // namespace tangent::calib
