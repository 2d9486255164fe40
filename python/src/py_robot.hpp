#pragma once
// The Python RobotModel: the model, its sphere cover and a kinematics buffer, shared by the
// filter bindings.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common.hpp"
#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/robot_model.hpp"
#include "tangent/constraints/sphere_cover.hpp"

namespace tangent::python {

struct PyRobot {
  std::shared_ptr<constraints::RobotModel> model;
  std::optional<constraints::SphereCover> spheres;
  std::optional<std::vector<std::string>> scene_links;  // the robot config's
  std::shared_ptr<constraints::Kinematics> kin;         // for fk(); not shared between threads

  static PyRobot load(const std::string& path, const std::map<std::string, std::string>& packages,
                      const std::string& spheres, const std::string& base_link, const std::string& tip_link);
  // the kinematics updated to q (checked: dof finite float64 entries)
  constraints::Kinematics& at(const py::handle& q);
  // index of a link by name; KeyError naming it otherwise
  int link(const std::string& name) const;
};

}  // namespace tangent::python
