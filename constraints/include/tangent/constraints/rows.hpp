#pragma once
// The m constraint rows k(q) <= 0 for one robot and one constraint set (constraints/README.md#the-constraint-rows), with
// analytic Jacobians J_k = dk/dq and the obstacle drift ψ_z = dk/dt. Built once; evaluate()
// allocates nothing.

#include <Eigen/Core>

#include <string>
#include <utility>
#include <vector>

#include "tangent/constraints/constraint_set.hpp"
#include "tangent/core/diagnostic.hpp"
#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/snapshot.hpp"
#include "tangent/constraints/sphere_cover.hpp"

namespace tangent::constraints {

enum class RowType { kJointLimit, kWorkspace, kPlane, kBox, kSelfCollision, kLinkPoint };
const char* toString(RowType type);

// What a row is about, so a status can name what is touching.
struct RowInfo {
  RowType type = RowType::kJointLimit;
  int joint = -1;         // joint limit rows
  int link = -1;          // sphere / point rows (index into RobotModel::links())
  int sphere = -1;        // index into the link's spheres
  int other_link = -1;    // self-collision
  int other_sphere = -1;
  std::string object;     // plane / box name, "workspace -x", link-point row name
  int slot = -1;          // live box rows: the slot (ConstraintSnapshot::boxes index)
};

// A point fixed on a link kept on one side of an axis-aligned bound in the base frame
// (the air hockey set: end-effector height, x_low, y bounds, wrist and elbow height).
struct LinkPointRow {
  std::string name;
  std::string link;
  Eigen::Vector3d point_link_m = Eigen::Vector3d::Zero();
  int axis = 2;            // 0 x, 1 y, 2 z
  double bound_m = 0;
  bool upper = false;      // true: x_axis <= bound; false: x_axis >= bound
};

struct RowSetOptions {
  double joint_margin_rad = 0;                    // shrinks every joint range on both sides
  std::vector<std::string> scene_links;           // empty: every link a joint moves
  std::vector<std::pair<std::string, std::string>> self_collision_pairs;  // link pairs
  double self_collision_margin_m = 0;
  std::vector<LinkPointRow> link_points;
  // Per scene link: the margin of its spheres' plane rows (the table), in place of the constraint
  // set's margin; its box and workspace rows keep the set's. A gripper's fingers must come close
  // to the table to grasp something small, but never into an obstacle.
  std::vector<std::pair<std::string, double>> plane_margins;
  // live mode: slots for this many perceived boxes (ConstraintSnapshot capacity), one row per slot
  // and scene sphere after the constraint set's own boxes, all off until setLiveBoxes() fills them
  int live_boxes = 0;
};

// What a live box row's value is while its slot is empty: far below every real row (a sphere 1 km
// outside a box), with no gradient and no drift, so that ATACOM's slack absorbs it exactly (c = 0,
// h = 0) and the row neither moves the arm nor shows in k_max.
inline constexpr double kOffRow = -1e3;

// How evaluate() places the live boxes at one step (constraints/README.md#live-boxes-and-stale-perception).
struct LiveTiming {
  double extrapolate_s = 0;       // each box moved along its velocity for this long
  double inflation_m = 0;         // added to the clearance of every live box row
  double inflation_rate_mps = 0;  // d(inflation)/dt, added to those rows' drift
  bool drift = true;              // the boxes' own velocities in the drift (false: pose held)
};

class RowSet {
 public:
  static Result<RowSet> build(const RobotModel& model, const SphereCover& cover, const ConstraintSet& scene,
                              const RowSetOptions& options);

  int rows() const { return static_cast<int>(info_.size()); }
  int dof() const { return kin_.dof(); }
  // the robot's velocity limits (RobotModel::limits(), rad/s or m/s per joint): the filter's
  // G = diag(v_max) when FilterConfig::v_max is left empty
  const Eigen::VectorXd& velocityLimits() const { return velocity_limits_; }
  const std::vector<RowInfo>& info() const { return info_; }
  RowType type(int row) const { return info_[static_cast<std::size_t>(row)].type; }
  // Link names for RowInfo::link / other_link (index into RobotModel::links()).
  const std::string& linkName(int link) const { return link_names_[static_cast<std::size_t>(link)]; }
  // One line naming the row for people: "box crate: fr3_link5 sphere 3", "joint_limit fr3_joint4",
  // "self_collision fr3_link1 sphere 2 / fr3_hand sphere 0". Allocates: off the control path.
  std::string describe(int row) const;

  // live box slots (RowSetOptions::live_boxes) and their boxes as last set
  int liveCapacity() const { return static_cast<int>(live_.size()); }
  const LiveBox& liveBox(int slot) const { return live_[static_cast<std::size_t>(slot)]; }
  // Copies one box per slot into the live rows; allocates nothing. Returns the problem of the
  // first bad box (check(); its slot in *bad_slot) and then changes nothing; kCapacity when the
  // count differs from liveCapacity().
  SnapshotProblem setLiveBoxes(const std::vector<LiveBox>& boxes, int* bad_slot = nullptr);
  void setLiveTiming(const LiveTiming& timing) { timing_ = timing; }
  const LiveTiming& liveTiming() const { return timing_; }

  // k (m), J_k_q (m x n), psi_z (m) at joint positions q
  void evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> k,
                Eigen::Ref<Eigen::MatrixXd> J_k_q, Eigen::Ref<Eigen::VectorXd> psi_z);

 private:
  struct RobotSphere {
    int link;
    Eigen::Vector3d center_link_m;
    double radius_m;
  };
  struct JointRow { int q; double mid, half; };
  RowSet(const RobotModel& model) : kin_(model) {}

  Kinematics kin_;
  std::vector<RobotSphere> spheres_;       // every sphere any row uses
  std::vector<int> scene_spheres_;         // indices into spheres_
  std::vector<double> plane_margin_;       // per scene sphere: its plane rows' margin (m)
  std::vector<JointRow> joint_rows_;
  ConstraintSet scene_;
  std::vector<std::pair<int, int>> self_pairs_;  // sphere indices
  double self_margin_m_ = 0;
  std::vector<LiveBox> live_;
  LiveTiming timing_;
  std::vector<LinkPointRow> points_;
  std::vector<int> point_links_;
  std::vector<RowInfo> info_;
  std::vector<std::string> link_names_;
  Eigen::VectorXd velocity_limits_;
  // per-step buffers
  std::vector<Eigen::Vector3d> x_;                              // sphere centres in base
  std::vector<Eigen::Matrix<double, 3, Eigen::Dynamic>> J_x_;  // their Jacobians
  Eigen::Matrix<double, 3, Eigen::Dynamic> J_point_;
};

// Signed distance from x to the surface of an oriented box (negative inside) and its gradient.
double boxSignedDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& center, const Eigen::Matrix3d& R_base_box,
                         const Eigen::Vector3d& size, Eigen::Vector3d* gradient);

}  // namespace tangent::constraints
