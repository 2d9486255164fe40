#pragma once
// The robot as the filter sees it: the serial chain from base_link to tip_link of a URDF, with
// every link below base_link attached (links off the chain, such as fingers, ride on joints held
// at configured values). Frames follow URDF: a joint's frame is its child link's frame.

#include <Eigen/Geometry>

#include <map>
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"
#include "tangent/constraints/robot_config.hpp"

namespace tangent::constraints {

enum class JointType { kRevolute, kContinuous, kPrismatic, kFixed };
const char* toString(JointType type);

// Geometry attached to a link (collision first, visual where a link has no collision element).
struct LinkGeometry {
  enum class Kind { kMesh, kBox, kCylinder, kSphere };
  Kind kind = Kind::kMesh;
  bool collision = true;             // false: taken from <visual>
  std::string mesh_path;             // resolved file path (kMesh)
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // mesh scale
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();  // box edges; cylinder (radius, length, 0); sphere (radius, 0, 0)
  Eigen::Isometry3d T_link_geometry = Eigen::Isometry3d::Identity();
};

struct Link {
  std::string name;
  int parent = -1;        // index into RobotModel::links(); -1 for base_link
  std::string joint;      // the joint from the parent ("" for base_link)
  JointType joint_type = JointType::kFixed;
  Eigen::Isometry3d T_parent_joint = Eigen::Isometry3d::Identity();  // joint origin
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // unit, in the joint (= child link) frame
  int q_index = -1;       // index into q when the joint is on the controlled chain
  double held_value = 0;  // joint value used when q_index < 0 (rad or m)
  std::vector<LinkGeometry> geometry;
};

// Limits of the controlled joints, in chain order.
struct JointLimits {
  std::string name;
  JointType type = JointType::kRevolute;
  double lower = 0, upper = 0;  // rad or m; +-inf for continuous joints
  double velocity = 0;          // rad/s or m/s, > 0
  double acceleration = 0;      // 0 when the URDF gives none (drake:acceleration)
};

class RobotModel {
 public:
  // `packages` maps package://NAME/ to a folder; entries override the config's.
  static Result<RobotModel> load(const RobotConfig& config,
                                 const std::map<std::string, std::string>& packages = {});
  // URDF directly: base_link defaults to the URDF's root, tip_link to the end of the only chain.
  static Result<RobotModel> loadUrdf(const std::string& urdf_path, std::string base_link = {},
                                     std::string tip_link = {},
                                     const std::map<std::string, std::string>& packages = {},
                                     const std::map<std::string, double>& held_joints = {});

  const std::string& name() const { return name_; }
  const std::string& urdfPath() const { return urdf_path_; }
  int dof() const { return static_cast<int>(limits_.size()); }
  const std::vector<JointLimits>& limits() const { return limits_; }
  const std::vector<Link>& links() const { return links_; }  // parents come before children
  int linkIndex(const std::string& name) const;  // -1 when absent
  int baseLink() const { return 0; }
  int tipLink() const { return tip_; }
  // Warnings found while loading (missing visual meshes, held joints defaulted, ...).
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Empty when q has dof() finite entries within the limits (tolerance `slack`), else why not.
  std::string checkConfiguration(const Eigen::VectorXd& q, double slack = 0) const;

 private:
  std::string name_, urdf_path_;
  std::vector<JointLimits> limits_;
  std::vector<Link> links_;
  int tip_ = 0;
  std::vector<std::string> warnings_;
};

}  // namespace tangent::constraints
