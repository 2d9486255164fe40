#pragma once
// The safety filter: rows + ATACOM core + saturation + a discrete-time guard + status, one call
// per control step (constraints/README.md#the-atacom-filter). Sizes are fixed at construction; step() allocates
// nothing, never throws and never outputs NaN.

#include <Eigen/Core>

#include <limits>
#include <vector>

#include "tangent/constraints/atacom.hpp"
#include "tangent/constraints/rows.hpp"

namespace tangent::constraints {

enum class FilterStatus { kOk, kScaled, kInfeasible, kInvalid, kStale };
const char* toString(FilterStatus status);

// What the filter is told. AtacomFilter::create() checks every field and names the one that is
// wrong (validate() in filter_config.hpp has the rules); the ranges are given beside each field.
struct FilterConfig {
  AtacomParams atacom;                  // τ in (0, 1); v_s, λ_c finite > 0
  double dt_s = 1.0 / 60;               // control period, finite > 0
  // β per row type (constraints/README.md#slack-variables)
  double beta_joint = 10, beta_scene = 10, beta_self = 10, beta_point = 10;  // finite > 0
  // G = diag(v_max), rad/s: one finite entry > 0 per joint; empty: the URDF velocity limits
  // (RowSet::velocityLimits()). Any other size is an error, never a silent default.
  Eigen::VectorXd v_max;
  // discrete-time guard (constraints/README.md#the-discrete-time-guard): every linearised row keeps
  // k + dt (J q̇ + ψ) <= max(k, (1 - γ) k); γ in [0, 1), 0 switches it off
  double guard_gamma = 0.5;
  // bound on |d^2 k / dq^2| of every row (m/rad^2 for sphere rows: about the arm's reach), >= 0
  double guard_curvature = 2.0;
  // finite > 0: an older policy action or robot state (or one dated in the future): brake, stale
  double stale_after_s = 0.1;
  // live perception (constraints/README.md#live-boxes-and-stale-perception), used only when the rows
  // have live box slots. A snapshot up to perception_trust_s old is trusted: its boxes are moved
  // along their tracked velocities. Older, every live box's clearance grows by
  // object_speed_max_mps x (age - perception_trust_s), the furthest any point of an object can
  // have moved unseen. Older than perception_brake_s, none yet, or dated in the future: brake, stale.
  double perception_trust_s = 0.1;    // finite > 0
  double perception_brake_s = 0.5;    // finite > perception_trust_s
  double object_speed_max_mps = 0.5;  // finite >= 0: bounds the speed of every point of an object
  // braking deceleration per joint, rad/s^2: one finite entry > 0 per joint; empty:
  // kDefaultDeceleration_radps2 for every joint. Any other size is an error.
  Eigen::VectorXd a_max;
};

inline constexpr double kDefaultDeceleration_radps2 = 10;

// The times of one control step, in seconds on the caller's clock. A struct rather than three
// doubles so that a call names them. An input is stale when it is older than
// FilterConfig::stale_after_s or dated after now_s by more than kFutureTolerance_s: a time from
// the future is a clock mix-up (or now_s swapped with another time), never fresh input.
struct StepTimes {
  double now_s = 0;          // the control tick being computed
  double action_time_s = 0;  // when the policy action was issued
  double state_time_s = 0;   // when q was measured
};

// How far a time may lie after now_s and still count as "now": rounding of the caller's clock
// arithmetic (a double holds Unix time to about 2.4e-7 s), far below any control period.
inline constexpr double kFutureTolerance_s = 1e-6;

// The rows that are touching (active within the slack tolerance: k > -τ, violated rows included)
// at one step, the closest first. A fixed-capacity list so that a status is a plain value the
// control loop can copy without allocating; AtacomFilter::touchingRows() has every one of them.
struct TouchingRows {
  static constexpr int kCapacity = 16;
  int count = 0;                      // entries in row[] (at most kCapacity)
  int row[kCapacity] = {};            // indices into RowSet::info(), largest k first
  double k[kCapacity] = {};           // their constraint values
};

// Which inputs made a step stale (FilterStep::stale_inputs, a bit set).
// kPerceptionIncomplete: the snapshot in use has obstacles without a slot (ConstraintSnapshot::untracked).
enum StaleInput : int { kStaleAction = 1, kStaleState = 2, kStalePerception = 4, kPerceptionIncomplete = 8 };

struct FilterStep {
  FilterStatus status = FilterStatus::kOk;
  int stale_inputs = 0;  // StaleInput bits; 0 unless status is stale
  double k_max = 0;      // largest constraint value (<= 0 safe)
  int k_max_row = -1;    // which row (RowSet::info())
  int touching = 0;      // rows with k > -τ (may exceed touching_rows.count)
  TouchingRows touching_rows;  // the `touching` rows with the largest k, RowSet::describe() names them

  // Output scaling (constraints/README.md#velocity-limits-and-output-scaling and
  // #the-discrete-time-guard). scale = |q̇_safe| / |q̇_u|, the ratio actually applied to the
  // unscaled safe velocity q̇_u = G (u_aux + B_q u_rfm) (AtacomFilter::unscaledVelocity()) by
  // saturation, the guard and, when stale, the deceleration clamp together; 1 when q̇_u = 0, 0 for
  // `invalid`. It can exceed 1: while braking, the clamp holds the ramp at a_max dt from the last
  // output where the filter bent it lower; and saturation and the guard shorten only the
  // tangential part B_q u_rfm (unless u_aux alone left the box), which need not be orthogonal to
  // the correction u_aux. The two factors themselves, each in [0, 1]:
  double scale = 1;
  double saturation_scale = 1;  // saturate()'s factor: s of the tangential part, or the uniform one
  double guard_scale = 1;       // the discrete-time guard's s of the tangential part

  // B_q's collapse (constraints/README.md#when-the-tangent-basis-collapses), from the ATACOM core:
  // sigma_max(B_q) = 1 / sigma_min(R), in (0, 1]: the largest gain B_q = M^-1/2 gives any
  // direction of the policy action. About 1 while some direction is free; -> 0 when the touching
  // rows lock every direction (as many independent touching rows as joints): the arm stops.
  double bq_sigma_max = 1;
  // sigma_min of the touching rows' H = J_k G (AtacomCore::touchingSigmaMin()): small when they
  // are (nearly) dependent or one cannot be moved off at this q (a kinematic singularity), so that
  // error correction has no direction to push along; +infinity when no row touches.
  double touching_sigma_min = std::numeric_limits<double>::infinity();
  // touching > AtacomFilter::dof(): more touching rows than joints. A count only: rows that all
  // depend on the same joints (spheres under one plane) leave other directions free;
  // bq_sigma_max says whether they lock every direction.
  bool over_constrained = false;

  // live mode only (0 otherwise): the age of the snapshot in use (now_s - its capture time;
  // +infinity before the first one) and the clearance its boxes were grown by
  double perception_age_s = 0;
  double perception_inflation_m = 0;
};

class AtacomFilter {
 public:
  // The filter for `rows`, or every problem of `config` (validate(), one Diagnostic per field, key
  // = the field: "v_max: has 6 entries, the robot has 7 joints"). An empty v_max becomes the
  // robot's velocity limits, an empty a_max kDefaultDeceleration_radps2; config() returns the
  // completed config. Construction allocates; step() never does.
  static Result<AtacomFilter> create(RowSet rows, FilterConfig config);

  int dof() const { return rows_.dof(); }
  int rows() const { return rows_.rows(); }
  const RowSet& rowSet() const { return rows_; }
  const FilterConfig& config() const { return config_; }

  // q (rad), policy joint velocity (rad/s) and the times they were measured / issued; writes
  // the safe joint velocity into dq_safe.
  FilterStep step(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq_policy,
                  const StepTimes& times, Eigen::Ref<Eigen::VectorXd> dq_safe);
  // the same without staleness (both inputs are fresh)
  FilterStep step(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& dq_policy,
                  Eigen::Ref<Eigen::VectorXd> dq_safe) {
    return step(q, dq_policy, StepTimes{}, dq_safe);
  }
  // An upstream stage (policy runner, Cartesian mapping) found invalid input: zero velocity,
  // status invalid, and the stale brake ramp restarts from zero, exactly as for NaN in step().
  FilterStep reject(Eigen::Ref<Eigen::VectorXd> dq_safe);
  // Live mode (RowSetOptions::live_boxes > 0): the newest snapshot's boxes fill the live rows and
  // its capture time dates them for every following step. Allocates nothing and takes bounded
  // time. A refused snapshot (the problem is returned; the bad slot in *bad_slot) changes
  // nothing: the previous one stays in use, and ages.
  SnapshotProblem setSnapshot(const ConstraintSnapshot& snapshot, int* bad_slot = nullptr);
  bool hasSnapshot() const { return has_snapshot_; }
  double snapshotCaptureTime() const { return capture_time_s_; }
  // evaluated constraint values of the last step
  const Eigen::VectorXd& k() const { return k_; }
  // the safe velocity of the last step before saturation and the guard, G (u_aux + B_q u_rfm)
  // (rad/s): FilterStep::scale is |dq_safe| / |unscaledVelocity()|
  const Eigen::VectorXd& unscaledVelocity() const { return dq_unscaled_; }
  // every touching row of the last step, in row order (capacity rows(): filling it never allocates)
  const std::vector<int>& touchingRows() const { return touching_; }

 private:
  AtacomFilter(RowSet rows, FilterConfig config);  // config validated and complete (create())

  RowSet rows_;
  FilterConfig config_;
  AtacomCore core_;
  Eigen::VectorXd k_, psi_, beta_, u_rfm_, u_aux_, u_tan_, u_, dq_, dq_unscaled_, dq_corr_, dq_tan_, Jdq_, Jtan_,
      previous_;
  Eigen::MatrixXd J_;
  std::vector<int> touching_;
  bool has_snapshot_ = false;
  double capture_time_s_ = 0;
  int untracked_ = 0;  // the snapshot's ConstraintSnapshot::untracked
};

}  // namespace tangent::constraints
