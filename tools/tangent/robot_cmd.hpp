#pragma once
// `tangent robot info|fk`: inspect a robot model.
#include <map>
#include <optional>
#include <ostream>
#include <string>

#include "tangent/constraints/mesh.hpp"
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
                              const std::string& tip_link = {}, bool use_config_spheres = true);

// "NAME=PATH" -> map entry; false with a reason on a malformed entry
bool parsePackage(const std::string& spec, std::map<std::string, std::string>* out, std::string* why);
// "q1,q2,..." -> vector; empty optional with a reason
std::optional<Eigen::VectorXd> parseJointList(const std::string& text, std::string* why);

void printInfo(const LoadedRobot& robot, std::ostream& out);
void printFk(const LoadedRobot& robot, const Eigen::VectorXd& q, bool json, std::ostream& out);

}  // namespace tangent::tools

namespace tangent::tools {

// The capsule (segment a-b, radius r) that encloses a link mesh: axis along the principal
// direction, radius the largest distance from that line, ends pulled in as far as the caps
// still hold every vertex.
struct Capsule {
  Eigen::Vector3d a = Eigen::Vector3d::Zero(), b = Eigen::Vector3d::Zero();
  double radius_m = 0;
  bool contains(const Eigen::Vector3d& p, double slack = 1e-12) const;
};
Capsule enclosingCapsule(const constraints::TriangleMesh& mesh);
// A closed triangulation whose faces all lie outside the capsule (so it contains the mesh too).
constraints::TriangleMesh capsuleMesh(const Capsule& capsule, int segments = 24, int rings = 6);
std::string toObj(const constraints::TriangleMesh& mesh, const std::string& comment);

// `tangent robot simplify`: one capsule OBJ per link with geometry into `dir`; returns the
// files written (link -> path), or the first error.
Result<std::map<std::string, std::string>> simplifyRobot(const constraints::RobotModel& model, const std::string& dir,
                                                         std::ostream& out);

}  // namespace tangent::tools
