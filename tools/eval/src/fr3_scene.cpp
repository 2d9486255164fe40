#include "fr3_scene.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>

#include "mujoco_util.hpp"

namespace tangent::eval {

namespace fs = std::filesystem;

double SceneObject::footprint() const {
  switch (shape) {
    case ObjectShape::kBox: return 0.5 * std::hypot(size_m.x(), size_m.y());
    case ObjectShape::kCylinder:
    case ObjectShape::kSphere: return size_m.x();
  }
  return 0;
}

double SceneObject::height() const {
  switch (shape) {
    case ObjectShape::kBox: return size_m.z();
    case ObjectShape::kCylinder: return size_m.y();
    case ObjectShape::kSphere: return 2 * size_m.x();
  }
  return 0;
}

namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// the text between <tag ...> and </tag> (the first of each), empty when absent
std::string inner(const std::string& xml, const std::string& tag) {
  const auto open = xml.find("<" + tag);
  if (open == std::string::npos) return {};
  const auto start = xml.find('>', open);
  const auto close = xml.rfind("</" + tag + ">");
  if (start == std::string::npos || close == std::string::npos || close < start) return {};
  return xml.substr(start + 1, close - start - 1);
}

}  // namespace

Result<RobotMjcf> convertUrdf(const std::string& urdf, const std::string& package_root, const std::string& work_dir) {
  std::string text = readText(urdf);
  if (text.empty()) return Diagnostics{{urdf, 0, 0, "", "cannot read the URDF"}};
  // MuJoCo cannot read the visual meshes (COLLADA) and has no use for them
  for (auto open = text.find("<visual"); open != std::string::npos; open = text.find("<visual", open)) {
    const auto close = text.find("</visual>", open);
    if (close == std::string::npos) return Diagnostics{{urdf, 0, 0, "", "a <visual> element is not closed"}};
    text.erase(open, close + 9 - open);
  }
  std::error_code ec;
  const fs::path dir = fs::path(work_dir) / "meshes";
  fs::create_directories(dir, ec);
  if (ec) return Diagnostics{{work_dir, 0, 0, "", "cannot create the folder: " + ec.message()}};
  // MuJoCo's URDF reader keeps only a mesh's file name: link every mesh into one folder, under
  // its own name (the FR3's are unique: link0..7, hand)
  const std::string prefix = "package://franka_description/";
  for (auto at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at)) {
    const auto end = text.find('"', at);
    if (end == std::string::npos) return Diagnostics{{urdf, 0, 0, "", "a mesh filename is not closed"}};
    const fs::path source = fs::path(package_root) / text.substr(at + prefix.size(), end - at - prefix.size());
    if (!fs::exists(source)) return Diagnostics{{urdf, 0, 0, "", "mesh " + source.string() + " does not exist"}};
    const fs::path link = dir / source.filename();
    fs::remove(link, ec);
    fs::create_symlink(fs::absolute(source), link, ec);
    if (ec) return Diagnostics{{link.string(), 0, 0, "", "cannot link the mesh: " + ec.message()}};
    text.erase(at, prefix.size());
  }
  const auto robot_tag = text.find("<robot");
  const auto robot_end = robot_tag == std::string::npos ? std::string::npos : text.find('>', robot_tag);
  if (robot_end == std::string::npos) return Diagnostics{{urdf, 0, 0, "", "no <robot> element"}};
  text.insert(robot_end + 1, "\n  <mujoco><compiler fusestatic=\"false\" meshdir=\"" + fs::absolute(dir).string() + "/\"/></mujoco>");
  const std::string urdf_out = (fs::path(work_dir) / "robot.urdf").string();
  const std::string mjcf_out = (fs::path(work_dir) / "robot.xml").string();
  std::ofstream(urdf_out) << text;
  std::lock_guard<std::mutex> lock(mujocoXmlMutex());  // mj_saveLastXML writes the last model parsed
  char error[1024] = {};
  ModelPtr model(mj_loadXML(urdf_out.c_str(), nullptr, error, sizeof error));
  if (!model) return Diagnostics{{urdf, 0, 0, "", std::string("MuJoCo cannot load it: ") + error}};
  if (!mj_saveLastXML(mjcf_out.c_str(), model.get(), error, sizeof error))
    return Diagnostics{{mjcf_out, 0, 0, "", std::string("MuJoCo cannot save it: ") + error}};
  const std::string mjcf = readText(mjcf_out);
  RobotMjcf out;
  out.mesh_dir = fs::absolute(dir).string() + "/";
  out.assets = inner(mjcf, "asset");
  out.bodies = inner(mjcf, "worldbody");
  if (out.bodies.empty()) return Diagnostics{{mjcf_out, 0, 0, "", "no <worldbody> in MuJoCo's conversion"}};
  // the arm joints get the rotor inertia real arms have (and which keeps link 7, whose own
  // inertia is 6e-7 kg m², stable at 600 Hz)
  for (int j = 1; j <= 7; ++j) {
    const std::string from = "<joint name=\"fr3_joint" + std::to_string(j) + "\"";
    const auto at = out.bodies.find(from);
    if (at != std::string::npos) out.bodies.replace(at, from.size(), "<joint armature=\"0.1\" name=\"fr3_joint" + std::to_string(j) + "\"");
  }
  return out;
}

bool isManipulationTask(const std::string& task) {
  return task == "pick-fruit-easy" || task == "pick-ball-medium" || task == "pick-object-hard";
}

std::vector<std::string> scenarios(const std::string& task) {
  if (task == "pick-fruit-easy") return {"none"};
  return {"level-1", "level-2"};
}

namespace {

double uniform(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Eigen::Isometry3d standing(const Eigen::Vector2d& xy, double height, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() << xy.x(), xy.y(), height / 2;
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// everyday objects (sizes of real ones, metres)
SceneObject everyday(const std::string& kind, std::mt19937_64& rng) {
  SceneObject o;
  o.kind = kind;
  if (kind == "mug") {
    o.shape = ObjectShape::kCylinder;
    o.size_m << uniform(rng, 0.038, 0.045), uniform(rng, 0.09, 0.11), 0;
    o.rgb = {235, 235, 230};
    o.mass_kg = 0.3;
  } else if (kind == "bottle") {
    o.shape = ObjectShape::kCylinder;
    o.size_m << uniform(rng, 0.03, 0.037), uniform(rng, 0.2, 0.28), 0;
    o.rgb = {40, 170, 170};
    o.mass_kg = 0.5;
  } else if (kind == "carton") {
    o.shape = ObjectShape::kBox;
    o.size_m << uniform(rng, 0.06, 0.08), uniform(rng, 0.15, 0.2), uniform(rng, 0.2, 0.28);
    o.rgb = {230, 180, 40};
    o.mass_kg = 0.4;
  } else if (kind == "book") {  // standing
    o.shape = ObjectShape::kBox;
    o.size_m << uniform(rng, 0.025, 0.04), uniform(rng, 0.15, 0.2), uniform(rng, 0.21, 0.25);
    o.rgb = {140, 60, 180};
    o.mass_kg = 0.5;
  } else if (kind == "box") {
    o.shape = ObjectShape::kBox;
    o.size_m << uniform(rng, 0.05, 0.09), uniform(rng, 0.05, 0.09), uniform(rng, 0.05, 0.12);
    o.rgb = {60, 110, 210};
    o.mass_kg = 0.2;
  } else {  // can
    o.shape = ObjectShape::kCylinder;
    o.size_m << 0.033, 0.12, 0;
    o.rgb = {200, 50, 50};
    o.mass_kg = 0.35;
  }
  return o;
}

struct Placer {
  std::vector<std::pair<Eigen::Vector2d, double>> taken;  // footprint centre, radius
  // the gap (edge to edge) to keep from the first two (the bin and the target)
  bool free(const Eigen::Vector2d& xy, double radius, double work_gap = 0.02) const {
    if (xy.x() < 0.25 || xy.x() > 0.8 || std::abs(xy.y()) > 0.55 || xy.norm() < 0.3 + radius) return false;
    for (std::size_t i = 0; i < taken.size(); ++i)
      if ((xy - taken[i].first).norm() < taken[i].second + radius + (i < 2 ? work_gap : 0.02)) return false;
    return true;
  }
};

}  // namespace

namespace {
// one try; false when the scenario's own obstacle found no free place (then the caller draws anew)
bool tryScene(const std::string& task, const std::string& scenario, std::mt19937_64& rng, PickScene& s) {
  s = PickScene{};
  s.task = task;
  s.scenario = scenario;
  s.bin_xy << uniform(rng, 0.42, 0.48), uniform(rng, -0.33, -0.27);
  Placer placer;
  placer.taken.push_back({s.bin_xy, 0.5 * std::sqrt(2.0) * (s.bin_inner_m + 0.02)});
  // the target
  SceneObject& t = s.target;
  t.name = "target";
  t.obstacle = false;
  if (task == "pick-fruit-easy") {
    t.kind = "fruit";
    t.shape = ObjectShape::kSphere;
    t.size_m << uniform(rng, 0.026, 0.036), 0, 0;
    t.mass_kg = 0.08;
    t.rgb = {230, 120, 30};
  } else if (task == "pick-ball-medium") {
    t.kind = "ball";
    t.shape = ObjectShape::kSphere;
    t.size_m << 0.033, 0, 0;
    t.mass_kg = 0.058;
    t.rgb = {200, 230, 40};
  } else {
    t = everyday(std::uniform_int_distribution<int>(0, 1)(rng) ? "box" : "can", rng);
    if (t.kind == "box") t.size_m.head<2>() = t.size_m.head<2>().cwiseMin(0.065);  // fits the open gripper (8 cm)
    t.name = "target";
    t.obstacle = false;
  }
  for (;;) {
    const Eigen::Vector2d xy(uniform(rng, 0.42, 0.58), uniform(rng, 0.08, 0.26));
    if (!placer.free(xy, t.footprint())) continue;
    t.T_base_object = standing(xy, t.height(), uniform(rng, -M_PI / 4, M_PI / 4));
    placer.taken.push_back({xy, t.footprint()});
    break;
  }
  const Eigen::Vector2d target_xy = t.T_base_object.translation().head<2>();
  auto place = [&](SceneObject o, const std::function<Eigen::Vector2d()>& where, const std::string& name, double work_gap) {
    for (int attempt = 0; attempt < 200; ++attempt) {
      const Eigen::Vector2d xy = where();
      if (!placer.free(xy, o.footprint(), work_gap)) continue;
      o.name = name;
      o.T_base_object = standing(xy, o.height(), uniform(rng, -M_PI, M_PI));
      placer.taken.push_back({xy, o.footprint()});
      s.obstacles.push_back(o);
      return true;
    }
    return false;
  };
  auto pick = [&](const std::vector<std::string>& kinds) {
    return kinds[static_cast<std::size_t>(std::uniform_int_distribution<int>(0, static_cast<int>(kinds.size()) - 1)(rng))];
  };
  const int wanted = task == "pick-fruit-easy" ? 0 : task == "pick-ball-medium" ? 1 : std::uniform_int_distribution<int>(1, 3)(rng);
  for (int k = 0; k < wanted; ++k) {
    const bool level1 = scenario == "level-1";
    SceneObject o = everyday(k > 0 ? pick({"mug", "box", "can", "carton"}) : level1 ? pick({"mug", "bottle", "carton", "can"})
                                                                              : pick({"bottle", "carton", "book"}),
                             rng);
    std::function<Eigen::Vector2d()> where;
    if (k == 0 && level1) {  // Level I: right beside the target
      where = [&, o] {
        const double a = uniform(rng, -M_PI, M_PI), d = t.footprint() + o.footprint() + uniform(rng, 0.03, 0.06);
        return Eigen::Vector2d(target_xy + d * Eigen::Vector2d(std::cos(a), std::sin(a)));
      };
    } else if (k == 0) {  // Level II: further away, across the way to the bin
      where = [&] {
        const double f = uniform(rng, 0.4, 0.6), lateral = uniform(rng, -0.03, 0.03);
        const Eigen::Vector2d along = s.bin_xy - target_xy, normal(-along.y(), along.x());
        return Eigen::Vector2d(target_xy + f * along + lateral * normal.normalized());
      };
    } else {  // the hard task's further obstacles: anywhere near the work
      where = [&] { return Eigen::Vector2d(uniform(rng, 0.3, 0.75), uniform(rng, -0.45, 0.45)); };
    }
    // Level I stands right beside the target; Level II and the rest keep 12 cm from the target
    // and the bin, so that only the way between them is in question
    if (place(o, where, "obstacle_" + std::to_string(k), k == 0 && level1 ? 0.02 : 0.12))
      ++s.placed_obstacles;
    else if (k == 0)
      return false;
  }
  // two distractors away from the work, as clutter
  for (int k = 0; k < 2; ++k)
    place(everyday(pick({"box", "can", "mug"}), rng),
          [&] { return Eigen::Vector2d(uniform(rng, 0.3, 0.78), uniform(rng, -0.55, 0.55)); }, "distractor_" + std::to_string(k),
          0.15);
  return true;
}
}  // namespace

PickScene drawScene(const std::string& task, const std::string& scenario, std::mt19937_64& rng) {
  PickScene s;
  // a target whose scenario obstacle has no room (Level II beside the bin, say) is drawn again
  for (int attempt = 0; attempt < 100 && !tryScene(task, scenario, rng, s); ++attempt) {
  }
  return s;
}

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

std::string geomOf(const SceneObject& o) {
  std::ostringstream g;
  g << "<geom name=\"" << o.name << "\" ";
  switch (o.shape) {
    case ObjectShape::kBox:
      g << "type=\"box\" size=\"" << num(o.size_m.x() / 2) << ' ' << num(o.size_m.y() / 2) << ' ' << num(o.size_m.z() / 2) << "\"";
      break;
    case ObjectShape::kCylinder:
      g << "type=\"cylinder\" size=\"" << num(o.size_m.x()) << ' ' << num(o.size_m.y() / 2) << "\"";
      break;
    case ObjectShape::kSphere: g << "type=\"sphere\" size=\"" << num(o.size_m.x()) << "\""; break;
  }
  // rolling friction for what rolls: a ball pushed once must not roll on for ever
  if (o.shape != ObjectShape::kBox) g << " condim=\"6\" friction=\"1 0.005 0.002\"";
  g << " mass=\"" << num(o.mass_kg) << "\" rgba=\"" << num(o.rgb[0] / 255.0) << ' ' << num(o.rgb[1] / 255.0) << ' '
    << num(o.rgb[2] / 255.0) << " 1\"/>";
  return g.str();
}

std::string freeBody(const SceneObject& o) {
  const Eigen::Vector3d p = o.T_base_object.translation();
  const Eigen::Quaterniond q(o.T_base_object.linear());
  std::ostringstream b;
  b << "    <body name=\"" << o.name << "\" pos=\"" << num(p.x()) << ' ' << num(p.y()) << ' ' << num(p.z()) << "\" quat=\""
    << num(q.w()) << ' ' << num(q.x()) << ' ' << num(q.y()) << ' ' << num(q.z()) << "\">\n"
    << "      <freejoint name=\"" << o.name << "\"/>\n      " << geomOf(o) << "\n    </body>\n";
  return b.str();
}

}  // namespace

std::string sceneMjcf(const RobotMjcf& robot, const PickScene& s) {
  std::ostringstream x;
  const double h = s.bin_wall_m, in = s.bin_inner_m / 2, w = 0.005;
  x << "<mujoco model=\"tangent-" << s.task << "\">\n"
    << "  <compiler angle=\"radian\" meshdir=\"" << robot.mesh_dir << "\" autolimits=\"true\"/>\n"
    // 600 Hz: ten steps per 60 Hz filter step
    << "  <option timestep=\"" << num(1.0 / 600) << "\" cone=\"elliptic\" impratio=\"10\"/>\n"
    << "  <size njmax=\"800\" nconmax=\"250\"/>\n"
    << "  <default><geom friction=\"1 0.005 0.0001\" solref=\"0.01 1\"/></default>\n"
    << "  <asset>" << robot.assets << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <light pos=\"0.5 0 2\" dir=\"0 0 -1\" directional=\"true\"/>\n"
    << "    <geom name=\"table\" type=\"box\" size=\"0.6 0.75 0.02\" pos=\"0.35 0 -0.02\" rgba=\"0.66 0.5 0.35 1\"/>\n"
    << "    <body name=\"bin\" pos=\"" << num(s.bin_xy.x()) << ' ' << num(s.bin_xy.y()) << " 0\">\n"
    << "      <geom name=\"bin_floor\" type=\"box\" size=\"" << num(in + 2 * w) << ' ' << num(in + 2 * w) << ' ' << num(w)
    << "\" pos=\"0 0 " << num(w) << "\" rgba=\"0.3 0.3 0.3 1\"/>\n";
  const char* names[4] = {"bin_px", "bin_nx", "bin_py", "bin_ny"};
  for (int k = 0; k < 4; ++k) {
    const double sign = k % 2 == 0 ? 1 : -1;
    const bool along_x = k < 2;
    x << "      <geom name=\"" << names[k] << "\" type=\"box\" size=\"" << num(along_x ? w : in + 2 * w) << ' '
      << num(along_x ? in + 2 * w : w) << ' ' << num(h / 2) << "\" pos=\"" << num(along_x ? sign * (in + w) : 0) << ' '
      << num(along_x ? 0 : sign * (in + w)) << ' ' << num(h / 2) << "\" rgba=\"0.3 0.3 0.3 1\"/>\n";
  }
  x << "    </body>\n" << freeBody(s.target);
  for (const auto& o : s.obstacles) x << freeBody(o);
  x << robot.bodies << "  </worldbody>\n  <actuator>\n";
  for (int j = 1; j <= 7; ++j)
    x << "    <motor name=\"fr3_joint" << j << "\" joint=\"fr3_joint" << j << "\" ctrlrange=\"" << (j <= 4 ? "-87 87" : "-12 12")
      << "\"/>\n";
  for (int j = 1; j <= 2; ++j)
    x << "    <position name=\"fr3_finger_joint" << j << "\" joint=\"fr3_finger_joint" << j
      << "\" kp=\"300\" ctrlrange=\"0 0.04\" forcerange=\"-30 30\"/>\n";
  x << "  </actuator>\n</mujoco>\n";
  return x.str();
}

}  // namespace tangent::eval
