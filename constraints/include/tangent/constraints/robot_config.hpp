#pragma once
// Robot config (constraints/README.md#robot-config): which URDF, how package:// URIs resolve, the chain
// the filter controls and the sphere cover to use.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::constraints {

struct RobotConfig {
  std::string name;
  std::string urdf;                              // as written: absolute or relative to `base_dir`
  std::map<std::string, std::string> packages;  // package name -> root, as written
  std::string base_link;
  std::string tip_link;
  std::string spheres;                           // optional; as written
  std::optional<std::vector<std::string>> scene_links;
  std::map<std::string, double> held_joints;     // joints outside the chain (fingers), rad or m

  std::string base_dir;  // folder of the file it was read from ("" = current folder)

  // `path` made absolute against base_dir unless it already is
  std::string resolve(const std::string& path) const;
};

inline constexpr const char* kRobotConfigFormat = "tangent/robot";
inline constexpr int kRobotConfigVersion = 1;

// `base_dir` is taken from `filename`'s folder.
Result<RobotConfig> parseRobotConfig(const std::string& text, const std::string& filename);
Result<RobotConfig> readRobotConfig(const std::string& path);
std::string writeRobotConfig(const RobotConfig& config);
Diagnostics saveRobotConfig(const RobotConfig& config, const std::string& path);

}  // namespace tangent::constraints
