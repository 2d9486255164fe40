#pragma once
// `tangent robot info|fk`: inspect a robot model.
#include <map>
#include <optional>
#include <ostream>
#include <string>

#include "tangent/constraints/robot_model.hpp"
#include "tangent/constraints/sphere_cover.hpp"

namespace tangent::tools {

struct LoadedRobot {
  constraints::RobotModel model;
  std::optional<constraints::SphereCover> spheres;
};

// ROBOT is a robot config (tangent/robot YAML) or a URDF. `packages` are NAME=PATH overrides;
// `spheres_path` overrides the config's sphere file. Errors come back as one line each.
// `base_link` / `tip_link` override the config's (or the URDF's defaults) when non-empty.
Result<LoadedRobot> loadRobot(const std::string& robot, const std::map<std::string, std::string>& packages,
                              const std::string& spheres_path, const std::string& base_link = {},
                              const std::string& tip_link = {});

// "NAME=PATH" -> map entry; false with a reason on a malformed entry
bool parsePackage(const std::string& spec, std::map<std::string, std::string>* out, std::string* why);
// "q1,q2,..." -> vector; empty optional with a reason
std::optional<Eigen::VectorXd> parseJointList(const std::string& text, std::string* why);

void printInfo(const LoadedRobot& robot, std::ostream& out);
void printFk(const LoadedRobot& robot, const Eigen::VectorXd& q, bool json, std::ostream& out);

}  // namespace tangent::tools
