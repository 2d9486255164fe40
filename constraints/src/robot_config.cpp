#include "tangent/constraints/robot_config.hpp"

#include <filesystem>
#include <set>

#include "tangent/core/yaml_reader.hpp"
#include "tangent/core/yaml_writer.hpp"

namespace tangent::constraints {

std::string RobotConfig::resolve(const std::string& path) const {
  namespace fs = std::filesystem;
  if (path.empty()) return path;
  const fs::path p(path);
  if (p.is_absolute() || base_dir.empty()) return p.lexically_normal().string();
  return (fs::path(base_dir) / p).lexically_normal().string();
}

Result<RobotConfig> parseRobotConfig(const std::string& text, const std::string& filename) {
  using detail::YamlNode;
  Diagnostics errors;
  detail::YamlReader r(filename, &errors);
  auto root = r.parse(text);
  if (!root) return errors;
  r.header(*root, kRobotConfigFormat, kRobotConfigVersion);

  RobotConfig c;
  c.base_dir = std::filesystem::path(filename).parent_path().string();
  if (auto v = r.string(r.required(*root, "name"))) c.name = *v;
  if (auto v = r.string(r.required(*root, "urdf"))) c.urdf = *v;
  if (auto v = r.string(r.required(*root, "base_link"))) c.base_link = *v;
  if (auto v = r.string(r.required(*root, "tip_link"))) c.tip_link = *v;
  if (auto n = r.optional(*root, "spheres"); n.present()) {
    if (auto v = r.string(n)) c.spheres = *v;
  }
  if (auto n = r.optional(*root, "packages"); n.present() && r.expectMap(n)) {
    for (const auto& kv : n.node) {
      const std::string key = kv.first.Scalar();
      if (auto v = r.string({kv.second, detail::childPath(n.path, key), n.node.Mark()}))
        c.packages[key] = *v;
    }
  }
  if (auto n = r.optional(*root, "scene_links"); n.present()) {
    if (auto v = r.strings(n)) {
      std::set<std::string> seen;
      for (std::size_t i = 0; i < v->size(); ++i)
        if (!seen.insert((*v)[i]).second)
          r.error(r.items(n)[i], "duplicate link '" + (*v)[i] + "'");
      c.scene_links = *v;
    }
  }
  if (auto n = r.optional(*root, "held_joints"); n.present() && r.expectMap(n)) {
    for (const auto& kv : n.node) {
      const std::string key = kv.first.Scalar();
      if (auto v = r.number({kv.second, detail::childPath(n.path, key), n.node.Mark()}))
        c.held_joints[key] = *v;
    }
  }
  if (!c.base_link.empty() && c.base_link == c.tip_link)
    r.error(r.optional(*root, "tip_link"), "tip_link must differ from base_link");
  if (!errors.empty()) return errors;
  return c;
}

Result<RobotConfig> readRobotConfig(const std::string& path) {
  return detail::parseFile(path, parseRobotConfig);
}

std::string writeRobotConfig(const RobotConfig& c) {
  using namespace detail;
  YamlOut out;
  out.field("format", kRobotConfigFormat).field("version", std::to_string(kRobotConfigVersion));
  out.field("name", yamlString(c.name)).field("urdf", yamlString(c.urdf));
  if (c.packages.empty()) {
    out.field("packages", "{}");
  } else {
    out.open("packages");
    for (const auto& [k, v] : c.packages) out.field(yamlString(k), yamlString(v));
    out.close();
  }
  out.field("base_link", yamlString(c.base_link)).field("tip_link", yamlString(c.tip_link));
  if (!c.spheres.empty()) out.field("spheres", yamlString(c.spheres));
  if (c.scene_links) out.field("scene_links", yamlList(*c.scene_links));
  if (!c.held_joints.empty()) {
    out.open("held_joints");
    for (const auto& [k, v] : c.held_joints) out.field(yamlString(k), yamlNumber(v));
    out.close();
  }
  return out.str();
}

Diagnostics saveRobotConfig(const RobotConfig& config, const std::string& path) {
  return detail::writeTextFileAtomic(path, writeRobotConfig(config));
}

}  // namespace tangent::constraints
