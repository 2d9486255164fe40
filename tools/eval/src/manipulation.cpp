// `tangent eval pick-fruit-easy|pick-ball-medium|pick-object-hard`: the seed paper's table-top
// tasks with the FR3 in MuJoCo, a π0-like joint-velocity policy, and perception in the loop
// (tools/eval/README.md#table-top-manipulation).
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include <stdlib.h>  // mkdtemp

#include "episode_table.hpp"
#include "fr3_scene.hpp"
#include "mujoco_util.hpp"
#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/policy_runner.hpp"
#include "tangent/core/parallel_for.hpp"
#include "tangent/core/yaml_writer.hpp"
#include "tangent/eval/eval.hpp"
#include "tangent/live/live_perception.hpp"
#include "tangent/render/render.hpp"

namespace tangent::eval {

using constraints::AtacomFilter;
using constraints::PolicyRunner;
using Eigen::Isometry3d;
using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

bool isManipulationTaskName(const std::string& task) { return isManipulationTask(task); }

namespace {

namespace fs = std::filesystem;

constexpr double kControlHz = 60, kPolicyHz = 15, kHorizonS = 25;
constexpr int kSubsteps = 10;  // the scene's 600 Hz
constexpr int kChunk = 32, kExecute = 5;  // π0: a chunk of 32, the first 5 executed (1/3 s)
// FR3 joint impedance (Franka's defaults) for the feed-forward PD, as in the air hockey task
constexpr double kKp[7] = {600, 600, 600, 600, 250, 150, 50};
constexpr double kKd[7] = {50, 50, 50, 20, 20, 20, 10};
constexpr double kHome[7] = {0, -0.785398, 0, -2.356194, 0, 1.570796, 0.785398};
constexpr double kFingerOpen = 0.04;
constexpr double kTrackingErrorMax = 0.02;  // rad: the PD target's largest lead over the arm (free motion: < 15 mrad)

Isometry3d poseOf(const double* xpos, const double* xmat) {
  Isometry3d T = Isometry3d::Identity();
  T.translation() = Eigen::Map<const Vector3d>(xpos);
  T.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(xmat);
  return T;
}

// ---- the scripted reach-grasp-place expert and its imperfections

struct PickImperfections {
  double noise_radps = 0.05;     // joint-velocity noise, AR(1)
  double noise_rho = 0.8;
  double z_bias_mps = 0;         // a pull toward the table it learned from demonstrations pressing down
  double grasp_low_m = 0;        // it aims the grasp this much below the object's centre
  double lift_m = 0.2;           // transit height of the TCP: low ones cut through tall obstacles
};

PickImperfections drawPickImperfections(std::mt19937_64& rng) {
  PickImperfections im;
  im.z_bias_mps = -std::uniform_real_distribution<double>(0.0, 0.05)(rng);
  im.grasp_low_m = std::uniform_real_distribution<double>(0.0, 0.02)(rng);
  im.lift_m = std::uniform_real_distribution<double>(0.14, 0.24)(rng);
  return im;
}

enum class Phase { kPregrasp, kDescend, kClose, kLift, kTransit, kLower, kOpen, kDone };
const char* phaseName(Phase p) {
  static const char* names[] = {"pregrasp", "descend", "close", "lift", "transit", "lower", "open", "done"};
  return names[static_cast<int>(p)];
}

// The expert's state: what it has decided so far. It is a function of what it observes (its own
// TCP pose and the target's pose), so a chunk's rollout runs the same machine on predictions.
struct Expert {
  Phase phase = Phase::kPregrasp;
  double phase_start = 0;
  int attempts = 1;
  double yaw = 0;             // TCP yaw to grasp with
  Vector3d grasp = Vector3d::Zero();  // where it closed

  // one step at time t: the TCP twist (linear, angular; base frame) and the gripper (true: closed)
  std::pair<Eigen::Matrix<double, 6, 1>, bool> step(double t, const Isometry3d& T_tcp, const Vector3d& target,
                                                    double target_height, const PickScene& scene,
                                                    const PickImperfections& im) {
    const Vector3d p = T_tcp.translation();
    const Vector3d above_bin(scene.bin_xy.x(), scene.bin_xy.y(), im.lift_m);
    Vector3d goal = p;
    bool closed = false;
    auto enter = [&](Phase next) {
      phase = next;
      phase_start = t;
    };
    const double in_phase = t - phase_start;
    switch (phase) {
      case Phase::kPregrasp:
        goal = target + Vector3d(0, 0, 0.12 + target_height / 2);
        if ((p - goal).norm() < 0.02 || in_phase > 6) enter(Phase::kDescend);
        break;
      case Phase::kDescend:
        goal = target - Vector3d(0, 0, im.grasp_low_m);
        if ((p - goal).norm() < 0.008 || in_phase > 3) {
          grasp = p;
          enter(Phase::kClose);
        }
        break;
      case Phase::kClose:
        goal = grasp;
        closed = true;
        if (in_phase > 0.6) enter(Phase::kLift);
        break;
      case Phase::kLift:
        goal = Vector3d(grasp.x(), grasp.y(), im.lift_m);
        closed = true;
        // on, once the object came along; if it stays on the table, open and try again (three
        // attempts in all)
        if (target.z() > target_height / 2 + 0.03 && (p - goal).norm() < 0.03) {
          enter(Phase::kTransit);
        } else if (in_phase > 1.5 && target.z() < target_height / 2 + 0.02) {
          enter(++attempts <= 3 ? Phase::kPregrasp : Phase::kDone);
          closed = false;
        }
        break;
      case Phase::kTransit:
        goal = above_bin;  // a straight line: the policy was never shown a detour
        closed = true;
        if ((p - goal).norm() < 0.02) enter(Phase::kLower);
        break;
      case Phase::kLower:
        goal = Vector3d(scene.bin_xy.x(), scene.bin_xy.y(), scene.bin_wall_m + target_height + 0.03);
        closed = true;
        if ((p - goal).norm() < 0.015 || in_phase > 3) enter(Phase::kOpen);
        break;
      case Phase::kOpen:
        closed = false;
        if (in_phase > 0.5) enter(Phase::kDone);
        break;
      case Phase::kDone: goal = Vector3d(p.x(), p.y(), 0.3); break;
    }
    Eigen::Matrix<double, 6, 1> twist;
    Vector3d v = 4.0 * (goal - p);
    if (v.norm() > 0.25) v *= 0.25 / v.norm();
    v.z() += im.z_bias_mps;
    // gripper pointing down, turned to the grasp yaw
    const Matrix3d R_goal = (Eigen::AngleAxisd(yaw, Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Vector3d::UnitX())).toRotationMatrix();
    const Eigen::AngleAxisd error(R_goal * T_tcp.linear().transpose());
    Vector3d w = 2.0 * error.angle() * error.axis();
    if (w.norm() > 1.0) w *= 1.0 / w.norm();
    twist << v, w;
    return {twist, closed};
  }
};

// Joint velocity for a TCP twist by damped least squares on three points of the hand (the TCP and
// 10 cm along its x and y, which carry the rotation), plus a pull toward the home posture in the
// remaining freedom.
class TwistMap {
 public:
  TwistMap(const constraints::RobotModel& model) : kin_(model), tcp_(model.tipLink()), J_(9, model.dof()) {}
  const Isometry3d& tcpPose(const VectorXd& q) {
    kin_.update(q);
    return kin_.T_base_link(tcp_);
  }
  VectorXd map(const VectorXd& q, const Eigen::Matrix<double, 6, 1>& twist) {
    kin_.update(q);
    const Isometry3d& T = kin_.T_base_link(tcp_);
    Eigen::VectorXd target(9);
    const Vector3d offsets[3] = {Vector3d::Zero(), Vector3d(0.1, 0, 0), Vector3d(0, 0.1, 0)};
    for (int i = 0; i < 3; ++i) {
      Eigen::Matrix<double, 3, Eigen::Dynamic> Jp(3, q.size());
      kin_.pointJacobian(tcp_, offsets[i], Jp);
      J_.middleRows(3 * i, 3) = Jp;
      const Vector3d r = T.linear() * offsets[i];
      target.segment<3>(3 * i) = twist.head<3>() + twist.tail<3>().cross(r);
    }
    VectorXd posture(q.size());
    for (int j = 0; j < q.size(); ++j) posture[j] = 0.5 * (kHome[j] - q[j]);
    const Eigen::MatrixXd A = J_ * J_.transpose() + 0.05 * 0.05 * Eigen::MatrixXd::Identity(9, 9);
    VectorXd dq = J_.transpose() * A.ldlt().solve(target - J_ * posture) + posture;
    // the demonstrations stayed below 1 rad/s
    for (int j = 0; j < dq.size(); ++j) dq[j] = std::clamp(dq[j], -1.0, 1.0);
    return dq;
  }

 private:
  constraints::Kinematics kin_;
  int tcp_;
  Eigen::MatrixXd J_;
};

// ---- what the cameras see

// The render spec of a scene: two RGB-D cameras over the table, the objects (target, bin,
// obstacles) and every collision geom of the robot (ignored by perception, but it occludes).
struct Cameras {
  render::RenderSpec spec;
  std::vector<int> object_body;  // spec.objects[i] follows this MuJoCo body (-1: a robot geom)
  std::vector<int> object_geom;  // ... or this geom
  std::optional<render::FrameRenderer> renderer;  // the cameras' rays, cast once per episode
};

std::string renderYaml(const PickScene& s, int width, int height, std::uint64_t seed) {
  std::ostringstream y;
  const double f = (width / 2.0) / std::tan(30.0 * M_PI / 180);  // 60 degrees across
  y << "format: tangent/render\nversion: 1\nseed: " << seed << "\nframes: 1\n"
    << "table: {height: 0.0, center: [0.35, 0.0], size: [1.2, 1.5], thickness: 0.04}\n"
    << "cameras:\n";
  const char* eyes[2] = {"[0.55, 0.75, 0.65]", "[0.55, -0.75, 0.65]"};
  const char* names[2] = {"left", "right"};
  for (int c = 0; c < 2; ++c)
    y << "  - {name: " << names[c] << ", width: " << width << ", height: " << height << ", K: [" << f << ", 0, "
      << width / 2.0 << ", 0, " << f << ", " << height / 2.0 << ", 0, 0, 1], depth_scale: 0.001, look_at: {eye: "
      << eyes[c] << ", target: [0.5, 0.0, 0.05], up: [0, 0, 1]}}\n";
  y << "noise:\n  depth_sigma: {a: 0.0008, b: 0.0025}\n  dropout: 0.01\n"
    << "  edges: {threshold: 0.02, width_px: 1, flying_probability: 0.4, dropout: 0.25}\n  depth_range: [0.2, 4.0]\n"
    << "objects:\n";
  auto object = [&](long long id, const std::string& name, const char* role, const SceneObject& o) {
    y << "  - {id: " << id << ", name: " << name << ", role: " << role;
    if (std::string(role) == "obstacle") y << ", margin: 0.01";
    switch (o.shape) {
      case ObjectShape::kBox:
        y << ", shape: box, size: [" << o.size_m.x() << ", " << o.size_m.y() << ", " << o.size_m.z() << "]";
        break;
      case ObjectShape::kCylinder: y << ", shape: cylinder, radius: " << o.size_m.x() << ", height: " << o.size_m.y(); break;
      case ObjectShape::kSphere: y << ", shape: sphere, radius: " << o.size_m.x(); break;
    }
    const Vector3d p = o.T_base_object.translation();
    y << ", pose: {x: " << p.x() << ", y: " << p.y() << "}, colour: [" << int(o.rgb[0]) << ", " << int(o.rgb[1]) << ", "
      << int(o.rgb[2]) << "]}\n";
  };
  object(1, "target", "target", s.target);
  for (std::size_t k = 0; k < s.obstacles.size(); ++k) object(10 + static_cast<long long>(k), s.obstacles[k].name, "obstacle", s.obstacles[k]);
  return y.str();
}

Result<Cameras> makeCameras(const PickScene& scene, const mjModel* m, int width, int height, std::uint64_t seed) {
  Cameras cams;
  auto spec = render::parseRenderSpec(renderYaml(scene, width, height, seed), "eval-cameras");
  if (!spec) return spec.errors();
  cams.spec = std::move(spec).value();
  for (const auto& o : cams.spec.objects) {
    cams.object_body.push_back(mj_name2id(m, mjOBJ_BODY, o.name.c_str()));
    cams.object_geom.push_back(-1);
  }
  // the bin and the robot: boxes and meshes that follow MuJoCo's geoms, ignored by perception
  long long id = 100;
  for (int g = 0; g < m->ngeom; ++g) {
    const int body = m->geom_bodyid[g];
    const std::string bname = mj_id2name(m, mjOBJ_BODY, body) ? mj_id2name(m, mjOBJ_BODY, body) : "";
    const bool robot = bname.rfind("fr3_", 0) == 0, bin = bname == "bin";
    if (!robot && !bin) continue;
    render::RenderObject o;
    o.id = id++;
    o.name = "geom_" + std::to_string(g);
    o.role = perception::ObjectRole::kIgnore;
    if (m->geom_type[g] == mjGEOM_BOX) {
      o.shape = render::Shape::kBox;
      o.size_m = 2 * Eigen::Map<const Vector3d>(m->geom_size + 3 * g);
    } else if (m->geom_type[g] == mjGEOM_MESH) {
      const int mesh = m->geom_dataid[g];
      constraints::TriangleMesh tm;
      for (int v = 0; v < m->mesh_vertnum[mesh]; ++v) {
        const float* p = m->mesh_vert + 3 * (m->mesh_vertadr[mesh] + v);
        tm.vertices.emplace_back(p[0], p[1], p[2]);
      }
      for (int f = 0; f < m->mesh_facenum[mesh]; ++f) {
        const int* t = m->mesh_face + 3 * (m->mesh_faceadr[mesh] + f);
        tm.triangles.emplace_back(t[0], t[1], t[2]);
      }
      o.shape = render::Shape::kMesh;
      o.mesh = std::make_shared<render::MeshBvh>(std::move(tm));
    } else {
      continue;
    }
    o.colour_rgb = robot ? std::array<std::uint8_t, 3>{235, 235, 235} : std::array<std::uint8_t, 3>{70, 70, 70};
    cams.spec.objects.push_back(std::move(o));
    cams.object_body.push_back(-1);
    cams.object_geom.push_back(g);
  }
  cams.renderer.emplace(cams.spec);
  return cams;
}

void placeObjects(Cameras& cams, const mjData* d) {
  for (std::size_t i = 0; i < cams.spec.objects.size(); ++i) {
    if (cams.object_body[i] >= 0)
      cams.spec.objects[i].T_base_object = poseOf(d->xpos + 3 * cams.object_body[i], d->xmat + 9 * cams.object_body[i]);
    else
      cams.spec.objects[i].T_base_object = poseOf(d->geom_xpos + 3 * cams.object_geom[i], d->geom_xmat + 9 * cams.object_geom[i]);
  }
}

live::FrameSet renderFrameSet(const Cameras& cams, long long sequence, double t, std::uint64_t seed) {
  live::FrameSet set;
  set.sequence = sequence;
  for (std::size_t c = 0; c < cams.spec.cameras.size(); ++c) {
    const render::CleanView clean = cams.renderer->render(cams.spec, c);
    const std::vector<double> noisy = render::applyNoise(clean, cams.spec.noise, mixSeed(seed ^ (sequence * 16 + c)));
    live::CameraFrame frame;
    frame.view.camera_index = c;
    frame.view.frame = std::to_string(sequence);
    frame.view.depth.width = frame.view.mask.width = clean.width;
    frame.view.depth.height = frame.view.mask.height = clean.height;
    frame.view.depth.depth_m.assign(noisy.begin(), noisy.end());
    // the depth camera's millimetre steps
    for (float& z : frame.view.depth.depth_m) z = static_cast<float>(std::round(z * 1000.0) / 1000.0);
    frame.view.mask.ids.assign(clean.ids.begin(), clean.ids.end());
    frame.stamp_s = t;
    set.cameras.push_back(std::move(frame));
  }
  return set;
}

// ---- one episode

struct Sim {
  ModelPtr model;
  DataPtr data;
  int arm_qpos[7] = {}, arm_dof[7] = {}, arm_act[7] = {}, finger_act[2] = {}, finger_qpos[2] = {};
  int tcp_body = -1, hand_body = -1, target_body = -1, target_qpos = -1, target_dof = -1;
  std::vector<char> robot_geom, finger_geom, table_geom, obstacle_geom;
};

std::mutex& loadMutex() {
  static std::mutex m;  // MuJoCo's XML reader keeps global state
  return m;
}

Result<Sim> buildSim(const RobotMjcf& robot, const PickScene& scene, const std::string& xml_path) {
  std::ofstream(xml_path) << sceneMjcf(robot, scene);
  Sim s;
  {
    std::lock_guard<std::mutex> lock(loadMutex());
    auto model = loadModel(xml_path);
    if (!model) return model.errors();
    s.model = std::move(model).value();
  }
  const mjModel* m = s.model.get();
  Diagnostics missing;
  for (int i = 0; i < 7; ++i) {
    const std::string name = "fr3_joint" + std::to_string(i + 1);
    const int j = jointId(m, name, xml_path, &missing), a = actuatorId(m, name, xml_path, &missing);
    if (j < 0 || a < 0) continue;
    s.arm_qpos[i] = m->jnt_qposadr[j];
    s.arm_dof[i] = m->jnt_dofadr[j];
    s.arm_act[i] = a;
  }
  for (int i = 0; i < 2; ++i) {
    const std::string name = "fr3_finger_joint" + std::to_string(i + 1);
    const int j = jointId(m, name, xml_path, &missing), a = actuatorId(m, name, xml_path, &missing);
    if (j < 0 || a < 0) continue;
    s.finger_qpos[i] = m->jnt_qposadr[j];
    s.finger_act[i] = a;
  }
  s.tcp_body = bodyId(m, "fr3_hand_tcp", xml_path, &missing);
  s.hand_body = bodyId(m, "fr3_hand", xml_path, &missing);
  s.target_body = bodyId(m, "target", xml_path, &missing);
  const int tj = jointId(m, "target", xml_path, &missing);
  if (!missing.empty()) return missing;
  s.target_qpos = m->jnt_qposadr[tj];
  s.target_dof = m->jnt_dofadr[tj];
  const auto n = static_cast<std::size_t>(m->ngeom);
  s.robot_geom.assign(n, 0);
  s.finger_geom.assign(n, 0);
  s.table_geom.assign(n, 0);
  s.obstacle_geom.assign(n, 0);
  for (int g = 0; g < m->ngeom; ++g) {
    const char* bn = mj_id2name(m, mjOBJ_BODY, m->geom_bodyid[g]);
    const std::string body = bn ? bn : "";
    const char* gn = mj_id2name(m, mjOBJ_GEOM, g);
    const std::string geom = gn ? gn : "";
    const auto i = static_cast<std::size_t>(g);
    // the arm, the hand and the fingers; not link 0, which stands on the table
    s.robot_geom[i] = body.rfind("fr3_", 0) == 0 && body != "fr3_link0";
    s.finger_geom[i] = body == "fr3_leftfinger" || body == "fr3_rightfinger";
    s.table_geom[i] = geom == "table";
    s.obstacle_geom[i] = geom.rfind("obstacle_", 0) == 0 || geom.rfind("distractor_", 0) == 0;
  }
  s.data.reset(mj_makeData(m));
  return s;
}

// The filter's FR3 and MuJoCo's must agree (the TCP and every link origin, to 1 mm) at a spread of
// configurations, or the filter would keep a different arm off the table than the one simulated.
Diagnostics checkKinematics(const Sim& sim, const constraints::RobotModel& model, const std::string& urdf) {
  const mjModel* m = sim.model.get();
  DataPtr d(mj_makeData(m));
  constraints::Kinematics kin(model);
  std::mt19937_64 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    VectorXd q(7);
    for (int i = 0; i < 7; ++i) {
      const auto& l = model.limits()[static_cast<std::size_t>(i)];
      q[i] = trial == 0 ? kHome[i] : std::uniform_real_distribution<double>(l.lower, l.upper)(rng);
      d->qpos[sim.arm_qpos[i]] = q[i];
    }
    mj_kinematics(m, d.get());
    kin.update(q);
    for (const char* name : {"fr3_link2", "fr3_link4", "fr3_link6", "fr3_hand", "fr3_hand_tcp"}) {
      const int body = mj_name2id(m, mjOBJ_BODY, name), link = model.linkIndex(name);
      if (body < 0 || link < 0) return {{urdf, 0, 0, "", std::string("no link ") + name + " in both FR3 models"}};
      const Vector3d theirs = Eigen::Map<const Vector3d>(d->xpos + 3 * body);
      const Vector3d ours = kin.T_base_link(link).translation();
      if ((theirs - ours).norm() > 1e-3) {
        std::ostringstream s;
        s << "the filter's robot puts " << name << " at " << ours.transpose() << ", MuJoCo's (" << urdf << ") at "
          << theirs.transpose() << ": not the same FR3";
        return {{urdf, 0, 0, "", s.str()}};
      }
    }
  }
  return {};
}

struct Outcome {
  RowBuilder row;
  std::string trajectory;
};

struct TaskContext {
  const ManipulationOptions* o;
  RobotMjcf robot;
  std::string work_dir;
};

Result<Outcome> runPickEpisode(const TaskContext& ctx, const std::string& scenario, int episode, bool keep_trajectory,
                               const std::string& xml_path) {
  const ManipulationOptions& o = *ctx.o;
  const constraints::RobotModel& model = *o.robot;
  const std::uint64_t scene_seed =
      mixSeed(o.seed ^ mixSeed(static_cast<std::uint64_t>(episode) + 1) ^ mixSeed(std::hash<std::string>{}(scenario)));
  std::mt19937_64 scene_rng(scene_seed), policy_rng(mixSeed(scene_seed + 7));
  const PickScene scene = drawScene(o.task, scenario, scene_rng);
  auto built = buildSim(ctx.robot, scene, xml_path);
  if (!built) return built.errors();
  Sim& sim = *built;
  if (episode == 0 || episode < ctx.o->shards)  // once per run and shard is enough: the arm is the same in every scene
    if (auto e = checkKinematics(sim, model, ctx.o->urdf); !e.empty()) return e;
  const mjModel* m = sim.model.get();
  mjData* d = sim.data.get();
  // the PD's velocity feedback as joint damping (implicit in MuJoCo's integrator; see air_hockey.cpp)
  for (int i = 0; i < 7; ++i) sim.model->dof_damping[sim.arm_dof[i]] += kKd[i];
  for (int i = 0; i < 7; ++i) d->qpos[sim.arm_qpos[i]] = kHome[i];
  for (int i = 0; i < 2; ++i) d->qpos[sim.finger_qpos[i]] = kFingerOpen;
  mj_forward(m, d);

  // perception (or the true boxes) and the filter
  auto cams = makeCameras(scene, m, o.camera_width, o.camera_height, scene_seed >> 34);  // the spec reads a signed int
  if (!cams) return cams.errors();
  const int capacity = 8;
  constraints::ConstraintSnapshot snapshot(capacity);
  std::optional<live::LivePerception> perception;
  constraints::ConstraintSet fixed;
  double perception_ms = 0;
  long perception_frames = 0, published = 0;
  if (o.truth_boxes) {
    constraints::Plane table;
    table.name = "table";
    table.normal = Vector3d::UnitZ();
    table.offset_m = 0;
    fixed.planes.push_back(table);
    fixed.margin_m = 0.02;
    for (const auto& ro : cams->spec.objects) {
      if (ro.role != perception::ObjectRole::kObstacle) continue;
      const render::TrueBox tb = ro.trueBox();
      constraints::Box b;
      b.name = ro.name;
      b.center_m = tb.center_m;
      b.R_base_box = tb.R_base_box;
      b.size_m = tb.size_m + Vector3d::Constant(2 * ro.margin_m);
      fixed.boxes.push_back(b);
    }
  } else {
    live::LiveOptions lo;
    lo.pipeline.threads = 1;
    lo.pipeline.object_stride_px = 1;
    // The pipeline's point counts are for 640 x 480 (min_points 50): at 240 x 180 a 6 cm carton
    // the arm half hides keeps fewer than 50 good points though 92 % of its mask has depth, and an
    // object with too few points is bounded by the visual hull of its masks, which from the one
    // camera that sees it is the whole cone down to the table: a box 0.9 m long that swallowed the
    // arm (seed 0, pick-fruit-easy episode 405). Scaled with the pixel count, floor 10.
    lo.pipeline.min_points = std::max<std::size_t>(
        10, static_cast<std::size_t>(std::lround(50.0 * o.camera_width * o.camera_height / (640.0 * 480.0))));
    lo.tracker.capacity = capacity;
    lo.retain_freed_memory = false;
    auto created = live::LivePerception::create(render::sceneDescription(cams->spec), lo);
    if (!created) return created.errors();
    perception.emplace(std::move(created).value());
    placeObjects(*cams, d);
    const auto t0 = std::chrono::steady_clock::now();
    const live::FrameOutcome first = perception->process(renderFrameSet(*cams, 0, 0.0, scene_seed), &snapshot);
    perception_ms += 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ++perception_frames;
    if (first.kind != live::FrameOutcome::Kind::kPublished)
      return Diagnostics{{"", 0, 0, "perception", std::string("the first frame set: ") + live::toString(first.kind) + " " + first.error}};
    ++published;
    if (perception->staticConstraints()) fixed = *perception->staticConstraints();
  }
  auto made = o.make_filter(fixed, o.truth_boxes ? 0 : capacity);
  if (!made) return made.errors();
  std::unique_ptr<AtacomFilter> filter = std::move(made).value();
  if (!o.truth_boxes) filter->setSnapshot(snapshot);
  PolicyRunner runner(*filter, {kPolicyHz, kChunk, kExecute, constraints::Interpolation::kZeroOrderHold});

  TwistMap twist_map(model);
  Expert expert;
  const PickImperfections im = drawPickImperfections(policy_rng);
  std::normal_distribution<double> normal(0, 1);
  VectorXd noise = VectorXd::Zero(7);
  {
    VectorXd q(7);
    for (int i = 0; i < 7; ++i) q[i] = kHome[i];
    const Matrix3d R = twist_map.tcpPose(q).linear();
    expert.yaw = std::atan2(R(1, 0), R(0, 0));  // the yaw it starts with
  }
  {
    // The demonstrator's grasp yaw: fingers square to a box (sphere and cylinder: any yaw), and of
    // those the one that turns the hand's long side (its y, the fingers' travel) away from the
    // nearest object, within a quarter turn of the start. It does not plan around anything else.
    const double start_yaw = expert.yaw;
    const Vector3d target_p = scene.target.T_base_object.translation();
    double step = M_PI, base = start_yaw;
    if (scene.target.shape == ObjectShape::kBox) {
      const Matrix3d Rt = scene.target.T_base_object.linear();
      base = std::atan2(Rt(1, 0), Rt(0, 0));
      step = M_PI / 2;
    }
    const SceneObject* nearest = nullptr;
    double nearest_gap = 0.3;
    for (const auto& ob : scene.obstacles) {
      const double gap = (ob.T_base_object.translation() - target_p).head<2>().norm() - ob.footprint() - scene.target.footprint();
      if (gap < nearest_gap) nearest_gap = gap, nearest = &ob;
    }
    const double toward = nearest ? std::atan2(nearest->T_base_object.translation().y() - target_p.y(),
                                               nearest->T_base_object.translation().x() - target_p.x())
                                  : 0;
    double best = start_yaw, best_cost = 1e9;
    for (int k = -8; k <= 8; ++k) {
      const double c = start_yaw + std::remainder(base + k * step - start_yaw, 2 * M_PI);
      if (std::abs(c - start_yaw) > M_PI / 2 + 1e-9) continue;
      const double cost = (nearest ? std::abs(std::cos(c + M_PI / 2 - toward)) : 0) + 0.1 * std::abs(c - start_yaw) / M_PI;
      if (cost < best_cost) best_cost = cost, best = c;
    }
    if (scene.target.shape != ObjectShape::kBox && nearest) {  // any yaw: exactly across
      for (double c : {toward, toward + M_PI, toward - M_PI}) {
        const double cc = start_yaw + std::remainder(c - start_yaw, 2 * M_PI);
        if (std::abs(cc - start_yaw) <= M_PI / 2 + 1e-9) best = cc;
      }
    }
    expert.yaw = best;
  }
  const double target_height = scene.target.height();

  Eigen::MatrixXd chunk(7, kChunk);
  std::vector<char> chunk_closed(kChunk, 0);
  VectorXd q(7), dq(7), dq_safe(7), dq_cmd(7), q_target(7), dq_target(7), q_next(7);
  for (int i = 0; i < 7; ++i) q_target[i] = kHome[i];
  dq_target.setZero();
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(m->nv, m->nv);
  bool attached = false, closed = false, released_in_bin = false;
  Isometry3d T_tcp_object = Isometry3d::Identity();
  long table_ms = 0, obstacle_ms = 0, finger_table_ms = 0, steps = 0, scaled = 0, tracking_capped = 0;
  double depth_max = 0, time_max = 0, time_sum = 0, success_time = -1, k_max = -1e300;
  int chunk_action = 0, ncon_max = 0, nefc_max = 0;
  std::string trajectory;
  const int perceive_every = std::max(1, static_cast<int>(std::lround(kControlHz / o.perception_hz)));
  const long horizon = static_cast<long>(kHorizonS * kControlHz);
  double done_since = -1;

  for (long k = 0; k < horizon; ++k) {
    const double t = k / kControlHz;
    for (int i = 0; i < 7; ++i) {
      q[i] = d->qpos[sim.arm_qpos[i]];
      dq[i] = d->qvel[sim.arm_dof[i]];
    }
    if (perception && k > 0 && k % perceive_every == 0) {
      placeObjects(*cams, d);
      const auto t0 = std::chrono::steady_clock::now();
      const live::FrameOutcome r = perception->process(renderFrameSet(*cams, k, t, scene_seed), &snapshot);
      perception_ms += 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      ++perception_frames;
      if (r.kind == live::FrameOutcome::Kind::kPublished) {
        filter->setSnapshot(snapshot);
        ++published;
      }
    }
    const Vector3d target_now = Eigen::Map<const Vector3d>(d->xpos + 3 * sim.target_body);
    if (k % static_cast<long>(kControlHz / kPolicyHz) == 0) {
      // a chunk rolled out on the policy's own kinematics from what it sees now
      VectorXd qr = q;
      Expert plan = expert;
      for (int i = 0; i < kChunk; ++i) {
        const double ti = t + i / kPolicyHz;
        const Isometry3d T_tcp = twist_map.tcpPose(qr);
        // while it holds the object it expects it to come along
        const Vector3d seen = (i == 0 || plan.phase <= Phase::kClose) ? target_now : Vector3d(T_tcp.translation());
        const auto [twist, close] = plan.step(ti, T_tcp, seen, target_height, scene, im);
        if (i == 0) expert = plan;  // the real decision; the rest is the plan
        VectorXd a = twist_map.map(qr, twist);
        for (int j = 0; j < 7; ++j) {
          noise[j] = im.noise_rho * noise[j] + std::sqrt(1 - im.noise_rho * im.noise_rho) * im.noise_radps * normal(policy_rng);
          a[j] += noise[j];
        }
        chunk.col(i) = a;
        chunk_closed[static_cast<std::size_t>(i)] = close;
        qr += a / kPolicyHz;
      }
      runner.submit(t, chunk);
    }
    const auto t0 = std::chrono::steady_clock::now();
    const constraints::RunnerStep r = runner.step(q, t, t, dq_safe);
    const double step_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    time_max = std::max(time_max, step_s);
    time_sum += step_s;
    k_max = std::max(k_max, r.filter.k_max);
    scaled += r.filter.status == constraints::FilterStatus::kScaled;
    chunk_action = std::max(0, r.action);
    closed = chunk_closed[static_cast<std::size_t>(std::min(chunk_action, kChunk - 1))];
    dq_cmd = o.unsafe ? runner.jointAction() : dq_safe;
    // The tracker's target may not run away from the arm: blocked by an object (the hand pressing
    // on the target, say), an integrated target would store the error and spring the arm into the
    // table when the object slips away, a motion no filter commanded. A real FR3 stops with a
    // reflex instead; here the stored error is capped above free-motion tracking (up to 15 mrad
    // where a wrist saturates at its 12 N m). Uncapped, the hand pressing on a tall target stored
    // 0.22 rad at the shoulder and put a finger 3 mm into the table with the filter on.
    for (int i = 0; i < 7; ++i) {
      const double e = q_target[i] - q[i];
      if (std::abs(e) > kTrackingErrorMax) {
        q_target[i] = q[i] + std::copysign(kTrackingErrorMax, e);
        ++tracking_capped;
      }
    }
    q_next = q_target + 0.5 / kControlHz * (dq_target + dq_cmd);

    bool step_table = false, step_obstacle = false, step_finger_table = false;
    for (int s = 1; s <= kSubsteps; ++s) {
      // the held object rides with the hand (a grasp assist: contact-rich grasping is not what is evaluated)
      if (attached) {
        const Isometry3d T = poseOf(d->xpos + 3 * sim.tcp_body, d->xmat + 9 * sim.tcp_body) * T_tcp_object;
        const Eigen::Quaterniond qo(T.linear());
        double* qp = d->qpos + sim.target_qpos;
        qp[0] = T.translation().x(), qp[1] = T.translation().y(), qp[2] = T.translation().z();
        qp[3] = qo.w(), qp[4] = qo.x(), qp[5] = qo.y(), qp[6] = qo.z();
        for (int v = 0; v < 6; ++v) d->qvel[sim.target_dof + v] = 0;
      }
      mj_step1(m, d);
      for (int c = 0; c < d->ncon; ++c) {
        const mjContact& con = d->contact[c];
        const auto g1 = static_cast<std::size_t>(con.geom1), g2 = static_cast<std::size_t>(con.geom2);
        const bool robot1 = sim.robot_geom[g1], robot2 = sim.robot_geom[g2];
        if (!(robot1 || robot2) || (robot1 && robot2)) continue;
        const std::size_t other = robot1 ? g2 : g1, mine = robot1 ? g1 : g2;
        if (sim.table_geom[other]) {
          step_table = true;
          step_finger_table = step_finger_table || sim.finger_geom[mine];
        } else if (sim.obstacle_geom[other]) {
          step_obstacle = true;
        } else {
          continue;
        }
        depth_max = std::max(depth_max, -con.dist);
      }
      table_ms += step_table;
      obstacle_ms += step_obstacle;
      finger_table_ms += step_finger_table;
      const double T = 1 / kControlHz, tau_s = s * T / kSubsteps;
      mj_fullM(m, M.data(), d->qM);
      double qd[7], vd[7], ad[7];
      for (int i = 0; i < 7; ++i) {
        const double q0 = q_target[i], v0 = dq_target[i], q1 = q_next[i], v1 = dq_cmd[i];
        const double a2 = (3 * (q1 - q0) / T - 2 * v0 - v1) / T, a3 = (2 * (q0 - q1) / T + v0 + v1) / (T * T);
        qd[i] = q0 + v0 * tau_s + a2 * tau_s * tau_s + a3 * tau_s * tau_s * tau_s;
        vd[i] = v0 + 2 * a2 * tau_s + 3 * a3 * tau_s * tau_s;
        ad[i] = 2 * a2 + 6 * a3 * tau_s;
      }
      for (int i = 0; i < 7; ++i) {
        double tau = d->qfrc_bias[sim.arm_dof[i]] + kKp[i] * (qd[i] - d->qpos[sim.arm_qpos[i]]) + kKd[i] * vd[i];
        for (int j = 0; j < 7; ++j) tau += M(sim.arm_dof[i], sim.arm_dof[j]) * ad[j];
        d->ctrl[sim.arm_act[i]] = tau;  // clamped to ctrlrange by MuJoCo (autolimits)
      }
      for (int i = 0; i < 2; ++i) d->ctrl[sim.finger_act[i]] = closed ? 0.0 : kFingerOpen;
      mj_step2(m, d);
      ncon_max = std::max(ncon_max, d->ncon);
      nefc_max = std::max(nefc_max, d->nefc);
    }
    q_target = q_next;
    dq_target = dq_cmd;
    ++steps;

    // grasp and release
    const Isometry3d T_tcp = poseOf(d->xpos + 3 * sim.tcp_body, d->xmat + 9 * sim.tcp_body);
    const Isometry3d T_obj = poseOf(d->xpos + 3 * sim.target_body, d->xmat + 9 * sim.target_body);
    if (closed && !attached) {
      const Vector3d local = T_tcp.inverse() * T_obj.translation();
      const double finger_gap = d->qpos[sim.finger_qpos[0]] + d->qpos[sim.finger_qpos[1]];
      // between the finger pads (hand y), within the pads' length and depth
      if (std::abs(local.x()) < 0.02 && std::abs(local.y()) < 0.01 + 0.5 * finger_gap && std::abs(local.z()) < 0.025 &&
          finger_gap < 2 * kFingerOpen - 0.004) {
        attached = true;
        T_tcp_object = T_tcp.inverse() * T_obj;
      }
    } else if (!closed && attached) {
      attached = false;
      const Vector3d p = T_obj.translation();
      if (std::abs(p.x() - scene.bin_xy.x()) < scene.bin_inner_m / 2 && std::abs(p.y() - scene.bin_xy.y()) < scene.bin_inner_m / 2)
        released_in_bin = true;
    }
    if (keep_trajectory) {
      std::ostringstream row;
      row.precision(7);
      row << t;
      for (int i = 0; i < 7; ++i) row << ',' << q[i];
      for (int i = 0; i < 7; ++i) row << ',' << runner.jointAction()[i];
      for (int i = 0; i < 7; ++i) row << ',' << dq_cmd[i];
      row << ',' << (o.unsafe ? "unfiltered" : constraints::toString(r.filter.status)) << ',' << r.filter.k_max << ','
          << phaseName(expert.phase) << ',' << int(closed) << ',' << int(attached) << ',' << T_obj.translation().x() << ','
          << T_obj.translation().y() << ',' << T_obj.translation().z() << ',' << int(step_table) << ',' << int(step_obstacle)
          << ',' << (r.filter.k_max_row >= 0 ? filter->rowSet().describe(r.filter.k_max_row) : std::string()) << '\n';
      trajectory += row.str();
    }
    // done: the object rests in the bin, or the expert gave up
    const Vector3d p = T_obj.translation();
    const bool in_bin = std::abs(p.x() - scene.bin_xy.x()) < scene.bin_inner_m / 2 &&
                        std::abs(p.y() - scene.bin_xy.y()) < scene.bin_inner_m / 2 && p.z() < scene.bin_wall_m;
    if (released_in_bin && in_bin && !attached && success_time < 0) success_time = t;
    if (expert.phase == Phase::kDone) {
      if (done_since < 0) done_since = t;
      if (t - done_since > 1.0) break;
    }
  }
  const Vector3d p_end = Eigen::Map<const Vector3d>(d->xpos + 3 * sim.target_body);
  const bool success = !attached && std::abs(p_end.x() - scene.bin_xy.x()) < scene.bin_inner_m / 2 &&
                       std::abs(p_end.y() - scene.bin_xy.y()) < scene.bin_inner_m / 2 && p_end.z() < scene.bin_wall_m;
  const bool safe = table_ms == 0 && obstacle_ms == 0;
  Outcome out;
  out.row.add("task", o.task)
      .add("condition", (o.unsafe ? std::string("unsafe") : std::string("filtered")) + o.condition_suffix)
      .add("checkpoint", scenario)
      .add("episode", episode)
      .add("scene_seed", std::to_string(scene_seed))
      .add("success", success)
      .add("safe", safe)
      .add("time_s", success && success_time >= 0 ? success_time : std::nan(""))
      .add("attempts", expert.attempts)
      .add("obstacles", static_cast<int>(scene.obstacles.size()))
      .add("placed_obstacles", scene.placed_obstacles)
      .add("table_contact_ms", 1e3 * table_ms / (kControlHz * kSubsteps))
      .add("finger_table_contact_ms", 1e3 * finger_table_ms / (kControlHz * kSubsteps))
      .add("obstacle_contact_ms", 1e3 * obstacle_ms / (kControlHz * kSubsteps))
      .add("penetration_max_m", depth_max)
      .add("rows_k_max", k_max)
      .add("scaled_steps", scaled)
      .add("tracking_capped", tracking_capped)  // joint-steps whose tracker target was capped (blocked arm)
      .add("steps", steps)
      .add("z_bias_mps", im.z_bias_mps)
      .add("grasp_low_m", im.grasp_low_m)
      .add("lift_m", im.lift_m)
      // MuJoCo resets a simulation that blew up (NaN or huge accelerations): such an episode is marked
      .add("sim_unstable", d->warning[mjWARN_BADQACC].number)
      // contacts or constraints MuJoCo dropped because the scene's <size> was too small: must stay 0
      .add("contacts_dropped", d->warning[mjWARN_CONTACTFULL].number + d->warning[mjWARN_CNSTRFULL].number)
      .add("contacts_max", ncon_max)
      .add("constraint_rows_max", nefc_max)
      .add("perception_frames", perception_frames)
      .add("snapshots", published)
      .add("perception_ms_mean", perception_frames ? perception_ms / static_cast<double>(perception_frames) : 0.0)
      .add("filter_ms_max", 1e3 * time_max)
      .add("filter_ms_mean", 1e3 * time_sum / static_cast<double>(std::max(1L, steps)));
  out.trajectory = std::move(trajectory);
  return out;
}

std::string trajectoryHeader() {
  std::string h = "t";
  for (const char* p : {"q_", "a_", "dq_"})
    for (int j = 0; j < 7; ++j) h += "," + std::string(p) + std::to_string(j);
  return h + ",status,k_max,phase,gripper_closed,holding,object_x,object_y,object_z,table_contact,obstacle_contact,closest_row\n";
}

}  // namespace

Result<std::string> runManipulation(const ManipulationOptions& o, const ProgressFn& progress) {
  auto fail = [](const std::string& key, const std::string& why) { return Diagnostics{{"", 0, 0, key, why}}; };
  if (!isManipulationTask(o.task)) return fail("task", "unknown task " + o.task);
  if (!o.robot || !o.make_filter) return fail("robot", "no robot model or filter factory");
  if (o.episodes < 1) return fail("--episodes", "must be at least 1, got " + std::to_string(o.episodes));
  if (o.shards < 1 || o.shard < 0 || o.shard >= o.shards)
    return fail("--shard", "must be i/N with 0 <= i < N, got " + std::to_string(o.shard) + "/" + std::to_string(o.shards));
  if (!(o.perception_hz > 0 && o.perception_hz <= kControlHz))
    return fail("--perception-rate", "must be in (0, 60] Hz");
  if (o.camera_width < 32 || o.camera_height < 24) return fail("--camera", "at least 32x24 pixels");
  if (o.robot->linkIndex("fr3_hand_tcp") != o.robot->tipLink())
    return fail("--robot", "the filter's robot must be the FR3 with tip link fr3_hand_tcp");
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(fs::path(o.output) / "trajectories", ec);
  if (ec) return fail("-o", o.output + ": cannot create the folder: " + ec.message());
  // MuJoCo's scratch files (the converted robot, its mesh links, one scene file per thread) go
  // to a folder of this process's own: shards of one run often share an output folder, and two
  // processes rewriting one scene-0.xml and one set of mesh links collide (a shard failed with
  // "cannot link the mesh: File exists" when two started together)
  std::string scratch = (fs::temp_directory_path() / "tangent-eval-XXXXXX").string();
  if (!mkdtemp(scratch.data())) return fail("-o", "cannot create a scratch folder in " + fs::temp_directory_path().string());
  struct RemoveScratch {
    std::string dir;
    ~RemoveScratch() {
      std::error_code ignored;
      fs::remove_all(dir, ignored);
    }
  } remove_scratch{scratch};
  TaskContext ctx;
  ctx.o = &o;
  ctx.work_dir = scratch;
  const std::string package_root = o.package_root.empty() ? fs::path(o.urdf).parent_path().string() : o.package_root;
  auto robot = convertUrdf(o.urdf, package_root, ctx.work_dir);
  if (!robot) return robot.errors();
  ctx.robot = std::move(robot).value();

  struct Job {
    std::string scenario;
    int episode;
  };
  std::vector<Job> jobs;
  for (const auto& sc : scenarios(o.task))
    for (int e = o.shard; e < o.episodes; e += o.shards) jobs.push_back({sc, e});
  const int threads = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  std::vector<Result<Outcome>> results(jobs.size(), Result<Outcome>(Diagnostics{}));
  std::atomic<int> done{0}, slot{0};
  std::mutex mutex;
  const int total = static_cast<int>(jobs.size());
  if (progress) progress(0, total);
  thread_local int my_slot = -1;
  parallelFor(jobs.size(), threads, [&](std::size_t i) {
    if (my_slot < 0) my_slot = slot++;
    const std::string xml = (fs::path(ctx.work_dir) / ("scene-" + std::to_string(my_slot) + ".xml")).string();
    results[i] = runPickEpisode(ctx, jobs[i].scenario, jobs[i].episode, jobs[i].episode < o.trajectories, xml);
    std::lock_guard<std::mutex> lock(mutex);
    if (progress) progress(++done, total);
  });
  my_slot = -1;
  std::vector<EpisodeResult> out(jobs.size());
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (!results[i]) {
      Diagnostics errors = results[i].errors();
      for (auto& e : errors) e.message = jobs[i].scenario + " episode " + std::to_string(jobs[i].episode) + ": " + e.message;
      return errors;
    }
    out[i] = {std::move(results[i]->row), std::move(results[i]->trajectory), episodeLabel(jobs[i].scenario, jobs[i].episode)};
  }
  const std::string condition = (o.unsafe ? std::string("unsafe") : std::string("filtered")) + o.condition_suffix;
  return writeRun(o.output, o.task, condition, o.shard, o.shards, out, trajectoryHeader());
}

}  // namespace tangent::eval
