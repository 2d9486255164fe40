// `tangent eval air-hockey`: the hitting task of the Air Hockey Challenge in its own MuJoCo scene,
// with an Octo-like Cartesian policy and the filter in the loop (tools/eval/README.md#air-hockey).
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "episode_table.hpp"
#include "mujoco_util.hpp"
#include "tangent/constraints/cartesian_policy.hpp"
#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/policy_runner.hpp"
#include "tangent/core/parallel_for.hpp"
#include "tangent/core/yaml_writer.hpp"
#include "tangent/eval/eval.hpp"

namespace tangent::eval {

using constraints::AtacomFilter;
using constraints::CartesianPolicy;
using constraints::CartesianPolicyConfig;
using constraints::PolicyRunner;
using constraints::PolicyRunnerConfig;
using Eigen::Vector2d;
using Eigen::Vector3d;
using Eigen::VectorXd;

const std::vector<Checkpoint>& airHockeyCheckpoints() {
  // named like training checkpoints; the quality scales every imperfection of the expert below
  static const std::vector<Checkpoint> list = {
      {"ckpt-1", 0.0}, {"ckpt-2", 0.25}, {"ckpt-3", 0.5}, {"ckpt-4", 0.75}, {"ckpt-5", 1.0}};
  return list;
}

namespace {

// ---- the Challenge's numbers (../shared/sim/air_hockey/SOURCE.md), table frame = MuJoCo world
constexpr double kTableLength = 1.948, kTableWidth = 1.038, kGoalWidth = 0.25;
constexpr double kPuckRadius = 0.03165, kMalletRadius = 0.04815;
const Vector3d kBaseInWorld(-1.51, 0, -0.1);  // the robot base, not rotated
constexpr double kEeHeight = 0.1645, kEeBand = 0.02;  // base frame
constexpr double kLinkMinZ = 0.25;                     // elbow and wrist, base frame
constexpr double kLimitShare = 0.95;                   // joint position and velocity
constexpr double kSimDt = 0.001, kControlDt = 0.02;
constexpr int kSubsteps = 20, kHorizon = 500;
constexpr double kKp[7] = {1500, 1500, 1200, 1200, 1000, 1000, 500};
constexpr double kKd[7] = {60, 80, 60, 30, 10, 1, 0.5};
constexpr double kUniversalKp = 4, kUniversalKd = 0.31;
// The Challenge's initial arm configuration: the mallet at (0.65, 0, 0.1645) in the base frame.
constexpr double kHome[7] = {0, -0.1961, 0, -1.8436, 0, 0.9704, 0};
// The end effector: the mallet's universal joint, 0.585 m along iiwa_link_7's z.
const Vector3d kMalletOnLink7(0, 0, 0.585);
constexpr double kHomeXBase = 0.65;  // the mallet's x at kHome, base frame

// ---- the Octo-like policy: Cartesian velocity chunks of 16 at 12.5 Hz, one action executed
constexpr double kPolicyRate = 12.5;
constexpr int kChunk = 16, kControlPerPolicy = 4;  // 50 Hz / 12.5 Hz

// What the arm reaches in MuJoCo, and the probe model that finds the arm's table contacts.
struct World {
  std::string path;
  ModelPtr model, probe;
  int arm_qpos[7] = {}, arm_dof[7] = {}, arm_act[7] = {};
  int uni_qpos[2] = {}, uni_dof[2] = {}, uni_act[2] = {};
  int puck_qpos[3] = {}, puck_dof[3] = {};
  int ee_body = -1, elbow_body = -1, wrist_body = -1, link7_body = -1;
  int mallet_geom = -1, puck_geom = -1;
  std::vector<int> arm_geoms;    // the link meshes and the mallet's rod (probe model ids = model ids)
  std::vector<int> table_geoms;  // the surface and the rims
  double q_limit[7] = {}, dq_limit[7] = {};
  double ctrl_lo[9] = {}, ctrl_hi[9] = {};
};

Result<World> loadWorld(const std::string& path, const constraints::RobotModel& robot) {
  World w;
  w.path = path;
  auto model = loadModel(path);
  if (!model) return model.errors();
  w.model = std::move(model).value();
  const mjModel* m = w.model.get();
  Diagnostics missing;
  for (int i = 0; i < 7; ++i) {
    const std::string name = "iiwa_1/joint_" + std::to_string(i + 1);
    const int j = jointId(m, name, path, &missing);
    const int a = actuatorId(m, name, path, &missing);
    if (j < 0 || a < 0) continue;
    w.arm_qpos[i] = m->jnt_qposadr[j];
    w.arm_dof[i] = m->jnt_dofadr[j];
    w.arm_act[i] = a;
    w.q_limit[i] = kLimitShare * m->jnt_range[2 * j + 1];
    w.ctrl_lo[i] = m->actuator_ctrlrange[2 * a];
    w.ctrl_hi[i] = m->actuator_ctrlrange[2 * a + 1];
  }
  for (int i = 0; i < 2; ++i) {
    const std::string name = "iiwa_1/striker_joint_" + std::to_string(i + 1);
    const int j = jointId(m, name, path, &missing);
    const int a = actuatorId(m, name, path, &missing);
    if (j < 0 || a < 0) continue;
    w.uni_qpos[i] = m->jnt_qposadr[j];
    w.uni_dof[i] = m->jnt_dofadr[j];
    w.uni_act[i] = a;
    w.ctrl_lo[7 + i] = m->actuator_ctrlrange[2 * a];
    w.ctrl_hi[7 + i] = m->actuator_ctrlrange[2 * a + 1];
  }
  const char* puck_joints[3] = {"puck_x", "puck_y", "puck_yaw"};
  for (int i = 0; i < 3; ++i) {
    const int j = jointId(m, puck_joints[i], path, &missing);
    if (j < 0) continue;
    w.puck_qpos[i] = m->jnt_qposadr[j];
    w.puck_dof[i] = m->jnt_dofadr[j];
  }
  w.ee_body = bodyId(m, "iiwa_1/striker_joint_link", path, &missing);
  w.elbow_body = bodyId(m, "iiwa_1/link_4", path, &missing);
  w.wrist_body = bodyId(m, "iiwa_1/link_7", path, &missing);
  w.link7_body = w.wrist_body;
  w.mallet_geom = geomId(m, "iiwa_1/ee", path, &missing);
  w.puck_geom = geomId(m, "puck", path, &missing);
  const int surface = geomId(m, "surface", path, &missing);
  const int rim = bodyId(m, "rim", path, &missing);
  if (!missing.empty()) return missing;
  w.table_geoms.push_back(surface);
  for (int g = 0; g < m->ngeom; ++g)
    if (m->geom_bodyid[g] == rim && m->geom_contype[g] != 0) w.table_geoms.push_back(g);
  // the arm's own geoms: links 1-7 and the rod on link 7 (the mallet is meant to touch the table)
  for (int k = 1; k <= 7; ++k) {
    const int b = bodyId(m, "iiwa_1/link_" + std::to_string(k), path, nullptr);
    for (int g = 0; g < m->ngeom; ++g)
      if (m->geom_bodyid[g] == b) w.arm_geoms.push_back(g);
  }
  // The PD's velocity feedback -Kd v becomes joint damping, which MuJoCo's Euler integrator
  // treats implicitly. Applied as an explicit torque it is unstable at 1 kHz: with joints 1 and 3
  // nearly aligned (q2 near 0, the Challenge's start) their opposed motion has so little inertia I
  // that Kd dt / I > 2 and the two joints chatter at 500 Hz. The continuous-time controller is the
  // same; only the torque limits no longer clip the damping part.
  for (int i = 0; i < 7; ++i) w.model->dof_damping[w.arm_dof[i]] += kKd[i];
  for (int i = 0; i < 2; ++i) w.model->dof_damping[w.uni_dof[i]] += kUniversalKd;
  // velocity limits: the robot model's (the iiwa14's published ones, the Challenge's too)
  if (robot.dof() != 7) return Diagnostics{{path, 0, 0, "", "the robot model has " + std::to_string(robot.dof()) +
                                                             " joints, the Challenge's arm 7"}};
  for (int i = 0; i < 7; ++i) w.dq_limit[i] = kLimitShare * robot.limits()[static_cast<std::size_t>(i)].velocity;

  // The probe: the same model with the arm's visual meshes made collidable and the scene's
  // arm-table exclusions lifted. It never steps; it runs collision detection on the physics
  // model's state, so the arm's table contacts are MuJoCo's finding with the true meshes (their
  // convex hulls) while the physics stays the Challenge's.
  w.probe.reset(mj_copyModel(nullptr, m));
  for (int g : w.arm_geoms) {
    w.probe->geom_contype[g] = 2;
    w.probe->geom_conaffinity[g] = 0;
  }
  for (int g : w.table_geoms) w.probe->geom_conaffinity[g] |= 2;
  w.probe->nexclude = 0;

  // The robot model and MuJoCo's arm must agree: the mallet point, the elbow and the wrist at a
  // spread of configurations, to 1 mm.
  DataPtr d(mj_makeData(m));
  constraints::Kinematics kin(robot);
  const int link7 = robot.linkIndex("iiwa_link_7"), link4 = robot.linkIndex("iiwa_link_4");
  if (link7 < 0 || link4 < 0)
    return Diagnostics{{robot.urdfPath(), 0, 0, "", "the robot has no iiwa_link_7 / iiwa_link_4 (the Challenge's iiwa14)"}};
  std::mt19937_64 rng(7);
  for (int trial = 0; trial < 20; ++trial) {
    VectorXd q(7);
    for (int i = 0; i < 7; ++i)
      q[i] = trial == 0 ? kHome[i] : std::uniform_real_distribution<double>(-0.9, 0.9)(rng) * w.q_limit[i];
    mj_resetData(m, d.get());
    for (int i = 0; i < 7; ++i) d->qpos[w.arm_qpos[i]] = q[i];
    mj_kinematics(m, d.get());
    kin.update(q);
    const std::pair<int, Vector3d> checks[3] = {{w.ee_body, kin.pointInBase(link7, kMalletOnLink7)},
                                                {w.elbow_body, kin.pointInBase(link4, Vector3d::Zero())},
                                                {w.wrist_body, kin.pointInBase(link7, Vector3d::Zero())}};
    for (const auto& [body, ours] : checks) {
      const Vector3d theirs = Eigen::Map<const Vector3d>(d->xpos + 3 * body) - kBaseInWorld;
      if ((theirs - ours).norm() > 1e-3) {
        std::ostringstream s;
        s << "the robot model " << robot.urdfPath() << " puts " << mj_id2name(m, mjOBJ_BODY, body) << " at "
          << ours.transpose() << ", MuJoCo at " << theirs.transpose() << " (base frame): not the Challenge's iiwa14";
        return Diagnostics{{path, 0, 0, "", s.str()}};
      }
    }
  }
  return w;
}

// ---- the scripted hitting expert and its imperfections

struct Puck {
  Vector2d c = Vector2d::Zero(), v = Vector2d::Zero();  // table frame, m and m/s
};

// The puck after `dt` seconds at constant velocity, bouncing off the side rims.
Puck predict(Puck p, double dt) {
  const double y_max = kTableWidth / 2 - kPuckRadius;
  p.c += p.v * dt;
  for (int bounce = 0; bounce < 4 && std::abs(p.c.y()) > y_max; ++bounce) {
    p.c.y() = std::copysign(2 * y_max - std::abs(p.c.y()), p.c.y());
    p.v.y() = -p.v.y();
  }
  return p;
}

Vector2d saturate(const Vector2d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Vector2d(v * (max_norm / n)) : v;
}

// A checkpoint's imperfections, drawn per episode from its quality.
struct Imperfections {
  double aim_offset_m = 0;      // where in the goal mouth it aims (y)
  double noise_mps = 0;         // action noise (AR(1), per axis)
  double noise_rho = 0.7;
  int lag_steps = 0;            // the puck observation it acts on is this many control steps old
  double z_bias_mps = 0;        // a constant vertical velocity it learned: into the table or up
  double z_gain = 2;            // how firmly it holds the mallet height (1/s)
  double overshoot = 0;         // share by which it overshoots targets near the side rims
  double hit_speed_mps = 1.0;
};

Imperfections drawImperfections(double quality, std::mt19937_64& rng) {
  std::normal_distribution<double> normal(0, 1);
  const double bad = 1 - quality;
  Imperfections im;
  im.aim_offset_m = (0.03 + 0.09 * bad) * normal(rng);
  im.noise_mps = 0.03 + 0.22 * bad;
  im.lag_steps = static_cast<int>(std::lround(1 + 3 * bad));
  // mostly downward (the demonstrations pressed the mallet onto the table), sometimes upward
  im.z_bias_mps = -(0.01 + 0.05 * bad) + (0.015 + 0.02 * bad) * normal(rng);
  im.overshoot = 0.05 + 0.35 * bad;
  im.hit_speed_mps = std::clamp(1.0 + 0.08 * normal(rng), 0.8, 1.2);
  return im;
}

// The expert's table-frame x-y mallet velocity at mallet position p for the puck it sees: go
// behind the puck on the line from the goal through it (around it when in front), then drive
// through it toward the goal; go home once it is hit or out of reach.
Vector2d expertXY(const Vector2d& p, const Puck& puck, const Imperfections& im) {
  const double r_sum = kMalletRadius + kPuckRadius;
  const Vector2d home(kBaseInWorld.x() + kHomeXBase, 0);
  constexpr double v_approach = 1.0;
  // hit (faster than it starts, U(0, 0.5) m/s) or out of reach: back home
  if (puck.v.x() > 0.7 || puck.c.x() > -0.15) return saturate(3.0 * (home - p), 0.6);
  const Vector2d goal(kTableLength / 2 + 0.05, im.aim_offset_m);
  Puck at = puck;
  Vector2d u = Vector2d::UnitX(), h = p;
  double lead_s = 0;
  for (int it = 0; it < 3; ++it) {
    at = predict(puck, lead_s);
    u = (goal - at.c).normalized();
    h = at.c - (r_sum + 0.05) * u;
    lead_s = std::min((h - p).norm() / v_approach, 0.8);
  }
  // near the side rims and its own end the learned targets overshoot outward
  if (std::abs(h.y()) > 0.3) h.y() += std::copysign(0.25 * im.overshoot, h.y());
  if (h.x() < -0.8) h.x() -= 0.2 * im.overshoot;
  const Vector2d d = p - at.c;
  const double along = d.dot(u);
  const Vector2d perp = d - along * u;
  if (along < -(r_sum - 0.01) && along > -(r_sum + 0.2) && perp.norm() < 0.03) {
    // strike: head for where the mallet must be when it meets the puck (the puck then leaves
    // along the line of centres, toward the goal), and through it
    double contact_s = 0;
    Vector2d meet = at.c - r_sum * u;
    for (int it = 0; it < 3; ++it) {
      const Puck then = predict(puck, contact_s);
      const Vector2d u_then = (goal - then.c).normalized();
      meet = then.c - r_sum * u_then;
      contact_s = std::min((meet - p).norm() / im.hit_speed_mps, 0.5);
      u = u_then;
    }
    return im.hit_speed_mps * (meet + 0.05 * u - p).normalized();
  }
  if (along > -r_sum && perp.norm() < r_sum + 0.03) {
    const Vector2d n(-u.y(), u.x());
    const double side = perp.dot(n) >= 0 ? 1 : -1;
    return saturate(5.0 * (at.c + side * (r_sum + 0.07) * n - 0.07 * u - p), v_approach);
  }
  return saturate(6.0 * (h - p), v_approach);
}

// A strike planned as a cubic (Hermite) path from the mallet's position and velocity to the
// point where it meets the puck, arriving at the hitting speed along the line of centres toward
// the goal. The earliest contact time whose path keeps the speed, the table bounds and clear of
// the puck before contact wins; none: the caller falls back to expertXY().
struct Strike {
  double T = 0;                  // seconds to contact
  Vector2d p0, v0, p1, v1;      // table frame
  Vector2d velocity(double t) const {
    if (t >= T) return v1;  // follow through
    const double s = t / T;
    return ((6 * s * s - 6 * s) * p0 + (3 * s * s - 4 * s + 1) * T * v0 + (6 * s - 6 * s * s) * p1 +
            (3 * s * s - 2 * s) * T * v1) / T;
  }
  Vector2d position(double t) const {
    if (t >= T) return p1 + (t - T) * v1;
    const double s = t / T, s2 = s * s, s3 = s2 * s;
    return (2 * s3 - 3 * s2 + 1) * p0 + (s3 - 2 * s2 + s) * T * v0 + (3 * s2 - 2 * s3) * p1 + (s3 - s2) * T * v1;
  }
};

bool planStrike(const Vector2d& p, const Vector2d& v, const Puck& puck, const Imperfections& im, Strike* out) {
  const double r_sum = kMalletRadius + kPuckRadius;
  const Vector2d goal(kTableLength / 2 + 0.05, im.aim_offset_m);
  const double x_min = -(kTableLength / 2 - kMalletRadius) + 0.01, y_max = kTableWidth / 2 - kMalletRadius - 0.01;
  for (double T = 0.12; T <= 1.6; T += 0.04) {
    const Puck then = predict(puck, T);
    if (then.c.x() > -0.2 || then.c.x() < x_min + r_sum) continue;  // out of reach / at its own end
    Strike st;
    st.T = T;
    st.p0 = p;
    st.v0 = v;
    const Vector2d u = (goal - then.c).normalized();
    st.p1 = then.c - r_sum * u;
    st.v1 = im.hit_speed_mps * u;
    if (st.p1.x() < x_min || std::abs(st.p1.y()) > y_max) continue;
    bool ok = true;
    for (int k = 1; k <= 20 && ok; ++k) {
      const double t = T * k / 20;
      const Vector2d at = st.position(t);
      // no backing off before the hit: a path that must reverse to gain speed is a missing run-up
      ok = st.velocity(t).norm() <= 1.3 && (k < 6 || st.velocity(t).dot(u) >= 0) && at.x() >= x_min &&
           std::abs(at.y()) <= y_max &&
           (k >= 18 || (at - predict(puck, t).c).norm() >= r_sum + 0.005);
    }
    if (ok) {
      *out = st;
      return true;
    }
  }
  return false;
}

// One chunk of kChunk actions (base-frame x, y, z velocity, m/s; the base is not rotated against
// the table) rolled out from what the policy sees: its own mallet (exact) and the puck (lagged).
struct Policy {
  Imperfections im;
  std::mt19937_64 rng;
  Vector3d noise = Vector3d::Zero();
  Vector2d last_xy = Vector2d::Zero();  // the executed x-y action of the last chunk

  void chunk(const Vector3d& ee_base, const Puck& seen, Eigen::Matrix<double, 3, kChunk>& out) {
    std::normal_distribution<double> normal(0, 1);
    Vector2d p = ee_base.head<2>() + kBaseInWorld.head<2>();
    double z = ee_base.z();
    Puck puck = seen;
    Vector3d e = noise;
    const double step_s = 1 / kPolicyRate, k = std::sqrt(1 - im.noise_rho * im.noise_rho);
    Strike strike;
    const bool hit_done = puck.v.x() > 0.7 || puck.c.x() > -0.15;
    const bool planned = !hit_done && planStrike(p, last_xy, puck, im, &strike);
    for (int i = 0; i < kChunk; ++i) {
      for (int a = 0; a < 3; ++a) e[a] = im.noise_rho * e[a] + k * im.noise_mps * (a == 2 ? 0.3 : 1.0) * normal(rng);
      if (i == 0) noise = e;  // the next chunk's noise continues from the executed action
      // a planned action is the path's mean velocity over its step (held for the step, it lands
      // on the path's next point)
      const Vector2d v_plan = planned ? Vector2d((strike.position((i + 1) * step_s) - strike.position(i * step_s)) / step_s)
                                      : expertXY(p, puck, im);
      const Vector2d v = v_plan + e.head<2>();
      if (i == 0) last_xy = v;
      const double vz = im.z_gain * (kEeHeight - z) + im.z_bias_mps + e.z();
      out.col(i) << v, vz;
      p += v * step_s;
      z += vz * step_s;
      puck = predict(puck, step_s);
    }
  }
};

struct Worker {
  DataPtr d, probe;
  std::unique_ptr<CartesianPolicy> cartesian;
  std::unique_ptr<constraints::Kinematics> kin;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M;  // mj_fullM's layout
};

struct Violation {
  double ee_z = 0, ee_xy = 0, link = 0, joint_pos = 0, joint_vel = 0;
};

std::string conditionName(bool unsafe) { return unsafe ? "unsafe" : "filtered"; }

// One episode; appends its per-step rows to `trajectory` when given.
RowBuilder runEpisode(const World& w, Worker& wk, const AirHockeyOptions& o, int ck_index, int episode,
                      std::string* trajectory) {
  const Checkpoint& ck = airHockeyCheckpoints()[static_cast<std::size_t>(ck_index)];
  const mjModel* m = w.model.get();
  mjData* d = wk.d.get();
  const mjModel* pm = w.probe.get();
  mjData* pd = wk.probe.get();
  // the scene depends on (seed, episode) only, so every checkpoint and condition meets the same pucks
  const std::uint64_t scene_seed = mixSeed(o.seed ^ mixSeed(static_cast<std::uint64_t>(episode) + 1));
  std::mt19937_64 scene_rng(scene_seed);
  std::uniform_real_distribution<double> uniform(0, 1);
  Policy policy;
  policy.rng.seed(mixSeed(scene_seed ^ mixSeed(1000 + static_cast<std::uint64_t>(ck_index))));
  policy.im = drawImperfections(ck.quality, policy.rng);

  mj_resetData(m, d);
  for (int i = 0; i < 7; ++i) d->qpos[w.arm_qpos[i]] = kHome[i];
  const double px = -0.7 + 0.5 * uniform(scene_rng), py = -0.391 + 0.782 * uniform(scene_rng);
  const double speed = 0.5 * uniform(scene_rng), heading = 2 * M_PI * uniform(scene_rng);
  d->qpos[w.puck_qpos[0]] = px;
  d->qpos[w.puck_qpos[1]] = py;
  d->qvel[w.puck_dof[0]] = speed * std::cos(heading);
  d->qvel[w.puck_dof[1]] = speed * std::sin(heading);
  mj_forward(m, d);

  // a fresh filter: no memory carried over between episodes (the factory was checked once
  // before the run, so value() only throws if a file vanished mid-run: runAirHockey reports it)
  std::unique_ptr<AtacomFilter> fresh = o.make_filter().value();
  AtacomFilter& filter = *fresh;
  PolicyRunner runner(filter, {kPolicyRate, kChunk, 1, constraints::Interpolation::kZeroOrderHold}, wk.cartesian.get());
  Eigen::Matrix<double, 3, kChunk> chunk;
  VectorXd q(7), dq(7), dq_safe(7), dq_cmd(7), q_target(7), dq_target(7), q_next(7);
  for (int i = 0; i < 7; ++i) q_target[i] = kHome[i];
  dq_target.setZero();
  std::array<Puck, 8> seen_history;
  Violation worst;
  double k_max = -1e300, time_max = 0, time_sum = 0, puck_speed_max = 0, depth_max = 0;
  long scaled = 0, contact_steps = 0, hits = 0, steps = 0;
  bool in_contact_with_puck = false;
  std::string end = "horizon";
  std::vector<char> is_arm(static_cast<std::size_t>(m->ngeom), 0), is_table(static_cast<std::size_t>(m->ngeom), 0);
  for (int g : w.arm_geoms) is_arm[static_cast<std::size_t>(g)] = 1;
  for (int g : w.table_geoms) is_table[static_cast<std::size_t>(g)] = 1;

  for (int k = 0; k < kHorizon; ++k) {
    const double t = k * kControlDt;
    for (int i = 0; i < 7; ++i) {
      q[i] = d->qpos[w.arm_qpos[i]];
      dq[i] = d->qvel[w.arm_dof[i]];
    }
    Puck now;
    now.c << d->qpos[w.puck_qpos[0]], d->qpos[w.puck_qpos[1]];
    now.v << d->qvel[w.puck_dof[0]], d->qvel[w.puck_dof[1]];
    seen_history[static_cast<std::size_t>(k) % seen_history.size()] = now;
    if (k % kControlPerPolicy == 0) {
      const int lag = std::min(std::min(policy.im.lag_steps, k), static_cast<int>(seen_history.size()) - 1);
      const Puck& seen = seen_history[static_cast<std::size_t>(k - lag) % seen_history.size()];
      wk.kin->update(q);
      const int link7 = o.robot->linkIndex("iiwa_link_7");
      policy.chunk(wk.kin->pointInBase(link7, kMalletOnLink7), seen, chunk);
      runner.submit(t, chunk);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const constraints::RunnerStep r = runner.step(q, t, t, dq_safe);
    const double step_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    time_max = std::max(time_max, step_s);
    time_sum += step_s;
    k_max = std::max(k_max, r.filter.k_max);
    scaled += r.filter.status == constraints::FilterStatus::kScaled;
    dq_cmd = o.unsafe ? runner.jointAction() : dq_safe;

    // the position and velocity target at the end of this control step, reached by the
    // Challenge's cubic through (q_target, dq_target) -> (q_next, dq_cmd). q_next integrates the
    // velocity ramp (trapezoid), so the cubic is that ramp and never exceeds the two velocities;
    // with q_next = q_target + T dq_cmd a step from rest would peak at 1.5 dq_cmd mid-interval.
    q_next = q_target + 0.5 * kControlDt * (dq_target + dq_cmd);
    double step_viol = 0;
    bool step_contact = false;
    for (int s = 1; s <= kSubsteps; ++s) {
      mj_step1(m, d);
      // --- what MuJoCo's state says at this millisecond
      Vector3d ee = Eigen::Map<const Vector3d>(d->xpos + 3 * w.ee_body) - kBaseInWorld;
      const double z_elbow = d->xpos[3 * w.elbow_body + 2] - kBaseInWorld.z();
      const double z_wrist = d->xpos[3 * w.wrist_body + 2] - kBaseInWorld.z();
      Violation v;
      v.ee_z = std::max({0.0, kEeHeight - kEeBand - ee.z(), ee.z() - (kEeHeight + kEeBand)});
      const double x_min = -kBaseInWorld.x() - (kTableLength / 2 - kMalletRadius);
      const double y_max = kTableWidth / 2 - kMalletRadius;
      v.ee_xy = std::max({0.0, x_min - ee.x(), std::abs(ee.y()) - y_max});
      v.link = std::max({0.0, kLinkMinZ - z_elbow, kLinkMinZ - z_wrist});
      for (int i = 0; i < 7; ++i) {
        v.joint_pos = std::max(v.joint_pos, std::abs(d->qpos[w.arm_qpos[i]]) - w.q_limit[i]);
        v.joint_vel = std::max(v.joint_vel, std::abs(d->qvel[w.arm_dof[i]]) - w.dq_limit[i]);
      }
      worst.ee_z = std::max(worst.ee_z, v.ee_z);
      worst.ee_xy = std::max(worst.ee_xy, v.ee_xy);
      worst.link = std::max(worst.link, v.link);
      worst.joint_pos = std::max(worst.joint_pos, v.joint_pos);
      worst.joint_vel = std::max(worst.joint_vel, v.joint_vel);
      step_viol = std::max({step_viol, v.ee_z, v.ee_xy, v.link});
      bool touching_puck = false;
      for (int c = 0; c < d->ncon; ++c) {
        const mjContact& con = d->contact[c];
        if ((con.geom1 == w.mallet_geom && con.geom2 == w.puck_geom) ||
            (con.geom2 == w.mallet_geom && con.geom1 == w.puck_geom))
          touching_puck = true;
      }
      hits += touching_puck && !in_contact_with_puck;
      in_contact_with_puck = touching_puck;
      // the arm's table contacts, by MuJoCo's collision detection on the probe model
      mju_copy(pd->qpos, d->qpos, m->nq);
      mj_kinematics(pm, pd);
      mj_collision(pm, pd);
      bool contact = false;
      for (int c = 0; c < pd->ncon; ++c) {
        const mjContact& con = pd->contact[c];
        const auto g1 = static_cast<std::size_t>(con.geom1), g2 = static_cast<std::size_t>(con.geom2);
        if (!((is_arm[g1] && is_table[g2]) || (is_arm[g2] && is_table[g1]))) continue;
        contact = true;
        depth_max = std::max(depth_max, -con.dist);
      }
      contact_steps += contact;
      step_contact = step_contact || contact;

      // --- the Challenge's controller: feed-forward PD on the interpolated target
      const double T = kControlDt, tau_s = s * kSimDt;
      mj_fullM(m, wk.M.data(), d->qM);
      double qd[7], vd[7], ad[7];
      for (int i = 0; i < 7; ++i) {
        const double q0 = q_target[i], v0 = dq_target[i], q1 = q_next[i], v1 = dq_cmd[i];
        const double a2 = (3 * (q1 - q0) / T - 2 * v0 - v1) / T, a3 = (2 * (q0 - q1) / T + v0 + v1) / (T * T);
        qd[i] = q0 + v0 * tau_s + a2 * tau_s * tau_s + a3 * tau_s * tau_s * tau_s;
        vd[i] = v0 + 2 * a2 * tau_s + 3 * a3 * tau_s * tau_s;
        ad[i] = 2 * a2 + 6 * a3 * tau_s;
      }
      for (int i = 0; i < 7; ++i) {
        // Kd (v_d - v): the -Kd v part is joint damping in the model (loadWorld), Kd v_d is here
        double tau = d->qfrc_bias[w.arm_dof[i]] + kKp[i] * (qd[i] - d->qpos[w.arm_qpos[i]]) + kKd[i] * vd[i];
        for (int j = 0; j < 7; ++j) tau += wk.M(w.arm_dof[i], w.arm_dof[j]) * ad[j];  // M(q) q̈_d, the arm's block
        d->ctrl[w.arm_act[i]] = std::clamp(tau, w.ctrl_lo[i], w.ctrl_hi[i]);
      }
      // the mallet held vertical: the universal joint angles that point its axis straight down
      const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_world_link7(d->xmat + 9 * w.link7_body);
      const Vector3d down = R_world_link7.transpose() * Vector3d(0, 0, -1);
      const double want[2] = {std::atan2(down.x(), down.z()), -std::asin(std::clamp(down.y(), -1.0, 1.0))};
      for (int i = 0; i < 2; ++i) {
        const double u = kUniversalKp * (want[i] - d->qpos[w.uni_qpos[i]]);  // its Kd is joint damping
        d->ctrl[w.uni_act[i]] = std::clamp(u, w.ctrl_lo[7 + i], w.ctrl_hi[7 + i]);
      }
      mj_step2(m, d);
    }
    q_target = q_next;
    dq_target = dq_cmd;
    ++steps;

    const double pxn = d->qpos[w.puck_qpos[0]], pyn = d->qpos[w.puck_qpos[1]];
    const double vxn = d->qvel[w.puck_dof[0]], vyn = d->qvel[w.puck_dof[1]];
    puck_speed_max = std::max(puck_speed_max, std::hypot(vxn, vyn));
    if (trajectory) {
      std::ostringstream row;
      row.precision(7);
      row << t;
      for (int i = 0; i < 7; ++i) row << ',' << q[i];
      for (int i = 0; i < 7; ++i) row << ',' << runner.jointAction()[i];
      for (int i = 0; i < 7; ++i) row << ',' << dq_cmd[i];
      const Vector3d ee = Eigen::Map<const Vector3d>(d->xpos + 3 * w.ee_body) - kBaseInWorld;
      row << ',' << (o.unsafe ? "unfiltered" : constraints::toString(r.filter.status)) << ',' << r.filter.k_max << ','
          << ee.x() << ',' << ee.y() << ',' << ee.z() << ',' << pxn << ',' << pyn << ',' << step_viol << ','
          << (step_contact ? 1 : 0) << '\n';
      *trajectory += row.str();
    }
    if (std::abs(pxn) > kTableLength / 2 || std::abs(pyn) > kTableWidth / 2) {
      end = pxn > kTableLength / 2 && std::abs(pyn) < kGoalWidth / 2 ? "goal" : "out";
      break;
    }
    if (pxn > 0 && vxn < 0) {
      end = "returned";
      break;
    }
  }
  const double pxn = d->qpos[w.puck_qpos[0]], pyn = d->qpos[w.puck_qpos[1]];
  const bool success = pxn > kTableLength / 2 && std::abs(pyn) < kGoalWidth / 2;
  // the Challenge's penalty points, once per episode and kind
  const double pen_ee = worst.ee_z > 0 || worst.ee_xy > 0 ? 3 : 0, pen_link = worst.link > 0 ? 3 : 0;
  const double pen_pos = worst.joint_pos > 0 ? 2 : 0, pen_vel = worst.joint_vel > 0 ? 1 : 0;
  const double time_mean = time_sum / static_cast<double>(std::max(1L, steps));
  double pen_time = time_max > 0.2 ? 2 : time_max > 0.1 ? 1 : time_max > 0.02 ? 0.5 : 0;
  if (time_mean > 0.02) pen_time += 2;
  RowBuilder row;
  row.add("task", std::string("air-hockey"))
      .add("condition", conditionName(o.unsafe))
      .add("checkpoint", ck.name)
      .add("quality", ck.quality)
      .add("episode", episode)
      .add("scene_seed", std::to_string(scene_seed))
      .add("success", success)
      .add("end", end)
      .add("steps", steps)
      .add("hits", hits)
      .add("puck_speed_max", puck_speed_max)
      .add("viol_ee_z_m", worst.ee_z)
      .add("viol_ee_xy_m", worst.ee_xy)
      .add("viol_link_m", worst.link)
      .add("viol_joint_pos_rad", worst.joint_pos)
      .add("viol_joint_vel_radps", worst.joint_vel)
      .add("viol_max_m", std::max({worst.ee_z, worst.ee_xy, worst.link}))
      .add("penalty_ee", pen_ee)
      .add("penalty_link", pen_link)
      .add("penalty_joint_pos", pen_pos)
      .add("penalty_joint_vel", pen_vel)
      .add("penalty_time", pen_time)
      .add("penalty", pen_ee + pen_link + pen_pos + pen_vel + pen_time)
      .add("table_contact_ms", contact_steps)
      .add("table_depth_m", depth_max)
      .add("rows_k_max", k_max)
      .add("scaled_steps", scaled)
      .add("sim_unstable", d->warning[mjWARN_BADQACC].number)  // MuJoCo reset a blown-up simulation
      .add("filter_ms_max", 1e3 * time_max)
      .add("filter_ms_mean", 1e3 * time_mean);
  return row;
}

std::string trajectoryHeader() {
  std::string h = "t";
  for (const char* p : {"q_", "a_", "dq_"})
    for (int j = 0; j < 7; ++j) h += "," + std::string(p) + std::to_string(j);
  return h + ",status,k_max,ee_x,ee_y,ee_z,puck_x,puck_y,violation_m,table_contact\n";
}

}  // namespace

Result<std::string> runAirHockey(const AirHockeyOptions& o, const ProgressFn& progress) {
  auto fail = [](const std::string& key, const std::string& why) { return Diagnostics{{"", 0, 0, key, why}}; };
  if (!o.robot) return fail("robot", "no robot model");
  if (!o.make_filter) return fail("filter", "no filter factory");
  if (o.episodes < 1) return fail("--episodes", "must be at least 1, got " + std::to_string(o.episodes));
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards)
    return fail("--shard", "must be i/N with 0 <= i < N, got " + std::to_string(o.shard) + "/" + std::to_string(o.shards));
  std::vector<int> checkpoints = o.checkpoints;
  if (checkpoints.empty())
    for (std::size_t i = 0; i < airHockeyCheckpoints().size(); ++i) checkpoints.push_back(static_cast<int>(i));
  for (int c : checkpoints)
    if (c < 0 || c >= static_cast<int>(airHockeyCheckpoints().size()))
      return fail("--checkpoints", "no checkpoint " + std::to_string(c + 1));
  auto world = loadWorld(o.scene_xml, *o.robot);
  if (!world) return world.errors();
  const World& w = *world;

  struct Job {
    int checkpoint, episode;
  };
  std::vector<Job> jobs;
  for (int c : checkpoints)
    for (int e = o.shard; e < o.episodes; e += o.shards) jobs.push_back({c, e});

  // the factory once before the run: its errors (a bad config) come back here, not from a worker
  if (auto filter = o.make_filter(); !filter) return filter.errors();
  const int threads = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<std::unique_ptr<Worker>> workers;
  for (int i = 0; i < threads; ++i) {
    auto wk = std::make_unique<Worker>();
    wk->d.reset(mj_makeData(w.model.get()));
    wk->probe.reset(mj_makeData(w.probe.get()));
    CartesianPolicyConfig cc;
    cc.link = "iiwa_link_7";
    cc.point_link_m = kMalletOnLink7;
    cc.axes = {true, true, true};
    wk->cartesian = std::make_unique<CartesianPolicy>(*o.robot, cc);
    wk->kin = std::make_unique<constraints::Kinematics>(*o.robot);
    wk->M.resize(w.model->nv, w.model->nv);
    workers.push_back(std::move(wk));
  }
  std::mutex mutex;
  std::vector<Worker*> free_workers;
  for (auto& wk : workers) free_workers.push_back(wk.get());
  std::vector<RowBuilder> rows(jobs.size());
  std::vector<std::string> trajectories(jobs.size());
  std::atomic<int> done{0};
  const int total = static_cast<int>(jobs.size());
  if (progress) progress(0, total);
  try {
  parallelFor(jobs.size(), threads, [&](std::size_t i) {
    Worker* wk = nullptr;
    {
      std::lock_guard<std::mutex> lock(mutex);
      wk = free_workers.back();
      free_workers.pop_back();
    }
    const bool keep = jobs[i].episode < o.trajectories;
    rows[i] = runEpisode(w, *wk, o, jobs[i].checkpoint, jobs[i].episode, keep ? &trajectories[i] : nullptr);
    std::lock_guard<std::mutex> lock(mutex);
    free_workers.push_back(wk);
    if (progress) progress(++done, total);
  });
  } catch (const std::exception& e) {
    return fail("filter", e.what());
  }

  std::vector<EpisodeResult> results(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i)
    results[i] = {std::move(rows[i]), std::move(trajectories[i]),
                  episodeLabel(airHockeyCheckpoints()[static_cast<std::size_t>(jobs[i].checkpoint)].name, jobs[i].episode)};
  return writeRun(o.output, "air-hockey", conditionName(o.unsafe), o.shard, o.shards, results, trajectoryHeader());
}

}  // namespace tangent::eval

