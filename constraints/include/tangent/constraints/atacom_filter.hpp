#pragma once
// The safety filter: rows + ATACOM core + saturation + a discrete-time guard + status, one call
// per control step (atacom.md §2, §5, §7, §8). Sizes are fixed at construction; step() allocates
// nothing, never throws and never outputs NaN.

#include <Eigen/Core>

#include <vector>

#include "tangent/constraints/atacom.hpp"
#include "tangent/constraints/rows.hpp"

namespace tangent::constraints {

enum class FilterStatus { kOk, kScaled, kInfeasible, kInvalid, kStale };
const char* toString(FilterStatus status);

struct FilterConfig {
  AtacomParams atacom;
  double dt_s = 1.0 / 60;               // control period
  // β per row type (atacom.md §2 step 4)
  double beta_joint = 10, beta_scene = 10, beta_self = 10, beta_point = 10;
  Eigen::VectorXd v_max;                // G = diag(v_max), rad/s; default: the URDF velocity limits
  // discrete-time guard (atacom.md §8): every linearised row keeps
  // k + dt (J q̇ + ψ) <= max(k, (1 - γ) k); 0 switches it off
  double guard_gamma = 0.5;
  // bound on |d^2 k / dq^2| of every row (m/rad^2 for sphere rows: about the arm's reach)
  double guard_curvature = 2.0;
  double stale_after_s = 0.1;           // older policy action or robot state: brake and say stale
  Eigen::VectorXd a_max;                // braking deceleration per joint, rad/s^2 (default 10)
};

// The rows that are touching (active within the slack tolerance: k > -τ, violated rows included)
// at one step, the closest first. A fixed-capacity list so that a status is a plain value the
// control loop can copy without allocating; AtacomFilter::touchingRows() has every one of them.
struct TouchingRows {
  static constexpr int kCapacity = 16;
  int count = 0;                      // entries in row[] (at most kCapacity)
  int row[kCapacity] = {};            // indices into RowSet::info(), largest k first
  double k[kCapacity] = {};           // their constraint values
};

struct FilterStep {
  FilterStatus status = FilterStatus::kOk;
  double k_max = 0;      // largest constraint value (<= 0 safe)
  int k_max_row = -1;    // which row (RowSet::info())
  int touching = 0;      // rows with k > -τ (may exceed touching_rows.count)
  TouchingRows touching_rows;  // the `touching` rows with the largest k, RowSet::describe() names them
  double scale = 1;      // how much of the unscaled safe velocity was sent
};

class AtacomFilter {
 public:
  AtacomFilter(RowSet rows, FilterConfig config);

  int dof() const { return rows_.dof(); }
  int rows() const { return rows_.rows(); }
  const RowSet& rowSet() const { return rows_; }
  const FilterConfig& config() const { return config_; }

  // q (rad), policy joint velocity (rad/s) and the times (s) they were measured / issued; writes
  // the safe joint velocity into dq_safe.
  FilterStep step(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq_policy,
                  double now_s, double action_time_s, double state_time_s, Eigen::Ref<Eigen::VectorXd> dq_safe);
  // the same without staleness (both inputs are fresh)
  FilterStep step(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq_policy,
                  Eigen::Ref<Eigen::VectorXd> dq_safe) {
    return step(q, dq_policy, 0, 0, 0, dq_safe);
  }
  // An upstream stage (policy runner, Cartesian mapping) found invalid input: zero velocity,
  // status invalid, and the stale brake ramp restarts from zero, exactly as for NaN in step().
  FilterStep reject(Eigen::Ref<Eigen::VectorXd> dq_safe);
  // evaluated constraint values of the last step
  const Eigen::VectorXd& k() const { return k_; }
  // every touching row of the last step, in row order (capacity rows(): filling it never allocates)
  const std::vector<int>& touchingRows() const { return touching_; }

 private:
  RowSet rows_;
  FilterConfig config_;
  AtacomCore core_;
  Eigen::VectorXd k_, psi_, beta_, u_rfm_, u_aux_, u_tan_, u_, dq_, dq_corr_, dq_tan_, Jdq_, Jtan_, previous_;
  Eigen::MatrixXd J_;
  std::vector<int> touching_;
};

}  // namespace tangent::constraints
