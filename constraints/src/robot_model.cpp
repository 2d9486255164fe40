#include "tangent/constraints/robot_model.hpp"

#include <console_bridge/console.h>
#include <tinyxml.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <deque>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include "tangent/core/yaml_reader.hpp"

namespace tangent::constraints {
namespace {

namespace fs = std::filesystem;

// urdfdom reports why it failed through console_bridge; capture that text for our error line.
class CaptureLog : public console_bridge::OutputHandler {
 public:
  CaptureLog() { console_bridge::useOutputHandler(this); }
  ~CaptureLog() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR && first_error.empty()) first_error = text;
  }
  std::string first_error;
};

// line numbers of <link>/<joint> elements and joint attributes urdfdom drops (drake:acceleration)
struct XmlIndex {
  std::map<std::string, int> link_line, joint_line;
  std::map<std::string, double> acceleration;
  std::map<std::string, std::string> parent_joint;  // child link -> joint
  std::map<std::string, std::string> parent_link;   // child link -> parent link
  std::string loop;  // "link 'x' has two parent joints 'a' and 'b'" when the tree is broken
  int loop_line = 0;
  std::string bad_origin;  // the first non-finite origin, naming its element
  int bad_origin_line = 0;
};

// every number of an origin's xyz / rpy (joint origins, visual and collision origins) must be
// finite; urdfdom would refuse "nan" without saying where
void checkOrigins(const TiXmlElement* e, const std::string& owner, XmlIndex* index) {
  for (const TiXmlElement* c = e->FirstChildElement(); c && index->bad_origin.empty(); c = c->NextSiblingElement()) {
    if (std::string(c->Value()) == "origin") {
      for (const char* attr : {"xyz", "rpy"}) {
        const char* text = c->Attribute(attr);
        if (!text) continue;
        std::istringstream in(text);
        std::string token;
        while (in >> token) {
          const double v = std::strtod(token.c_str(), nullptr);
          if (!std::isfinite(v)) {
            index->bad_origin = owner + ": origin " + attr + " has a non-finite value '" + token + "'";
            index->bad_origin_line = c->Row();
            return;
          }
        }
      }
    }
    checkOrigins(c, owner, index);
  }
}

void indexXml(const TiXmlElement* robot, XmlIndex* index) {
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    if (index->bad_origin.empty()) checkOrigins(e, std::string(e->Value()) + " '" + name + "'", index);
    if (std::string(e->Value()) == "link") index->link_line[name] = e->Row();
    if (std::string(e->Value()) == "joint") {
      index->joint_line[name] = e->Row();
      // a link with two parents closes a loop; urdfdom would refuse it (and leak the model)
      if (const TiXmlElement* child = e->FirstChildElement("child"); child && child->Attribute("link")) {
        const std::string link = child->Attribute("link");
        if (const TiXmlElement* parent = e->FirstChildElement("parent"); parent && parent->Attribute("link"))
          index->parent_link.emplace(link, parent->Attribute("link"));
        const auto [it, inserted] = index->parent_joint.emplace(link, name);
        if (!inserted && index->loop.empty()) {
          index->loop = "link '" + link + "' has two parent joints '" + it->second + "' and '" + name +
                        "' (a kinematic loop)";
          index->loop_line = e->Row();
        }
      }
      if (const TiXmlElement* limit = e->FirstChildElement("limit")) {
        double a = 0;
        if (limit->QueryDoubleAttribute("drake:acceleration", &a) == TIXML_SUCCESS)
          index->acceleration[name] = a;
      }
    }
  }
  // following parents from any link must end at a root, not come back around
  for (const auto& start : index->parent_link) {
    if (!index->loop.empty()) break;
    std::string link = start.first;
    for (std::size_t steps = 0; index->parent_link.count(link); ++steps) {
      link = index->parent_link.at(link);
      if (steps > index->parent_link.size()) {
        index->loop = "joints close a kinematic loop through link '" + start.first + "'";
        index->loop_line = index->joint_line[index->parent_joint[start.first]];
        break;
      }
    }
  }
}

Eigen::Isometry3d toIsometry(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z)
                   .normalized()
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

bool finitePose(const urdf::Pose& p) {
  return std::isfinite(p.position.x) && std::isfinite(p.position.y) && std::isfinite(p.position.z) &&
         std::isfinite(p.rotation.x) && std::isfinite(p.rotation.y) && std::isfinite(p.rotation.z) &&
         std::isfinite(p.rotation.w);
}

}  // namespace

const char* toString(JointType type) {
  switch (type) {
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
    default: return "fixed";
  }
}

Result<RobotModel> RobotModel::load(const RobotConfig& config,
                                    const std::map<std::string, std::string>& packages) {
  std::map<std::string, std::string> roots;
  for (const auto& [name, root] : config.packages) roots[name] = config.resolve(root);
  for (const auto& [name, root] : packages) roots[name] = root;
  auto model = loadUrdf(config.resolve(config.urdf), config.base_link, config.tip_link, roots,
                        config.held_joints);
  if (model.ok() && !config.name.empty()) model.value().name_ = config.name;
  return model;
}

Result<RobotModel> RobotModel::loadUrdf(const std::string& urdf_path, std::string base_link,
                                        std::string tip_link,
                                        const std::map<std::string, std::string>& packages,
                                        const std::map<std::string, double>& held_joints) {
  Diagnostics errors;
  auto fail = [&](int line, const std::string& key, const std::string& message) {
    errors.push_back({urdf_path, line, line ? 1 : 0, key, message});
    return Result<RobotModel>(errors);
  };
  auto text = detail::readTextFile(urdf_path, &errors);
  if (!text) return errors;

  // XML first, for a line number urdfdom would not give
  TiXmlDocument doc;
  doc.Parse(text->c_str());
  if (doc.Error())
    return fail(doc.ErrorRow(), "", std::string("bad XML: ") + doc.ErrorDesc());
  const TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot")
    return fail(robot ? robot->Row() : 1, "", "not a URDF: the root element must be <robot>");
  XmlIndex xml;
  indexXml(robot, &xml);
  if (!xml.loop.empty()) return fail(xml.loop_line, "", xml.loop);
  if (!xml.bad_origin.empty()) return fail(xml.bad_origin_line, "", xml.bad_origin);

  urdf::ModelInterfaceSharedPtr urdf;
  std::string why;
  {
    CaptureLog log;
    urdf = urdf::parseURDF(*text);
    why = log.first_error;
  }
  if (!urdf) return fail(0, "", "invalid URDF: " + (why.empty() ? std::string("urdfdom refused it") : why));

  RobotModel m;
  m.name_ = urdf->getName();
  m.urdf_path_ = urdf_path;
  if (base_link.empty()) base_link = urdf->getRoot()->name;
  const auto base = urdf->getLink(base_link);
  if (!base) return fail(0, "base_link", "unknown link '" + base_link + "' in the URDF");
  if (tip_link.empty()) {
    // the end of the only chain below base_link
    auto link = base;
    while (link->child_links.size() == 1) link = link->child_links.front();
    if (!link->child_links.empty())
      return fail(xml.link_line[link->name], "tip_link",
                  "the URDF branches at link '" + link->name + "'; give tip_link");
    tip_link = link->name;
  }
  const auto tip = urdf->getLink(tip_link);
  if (!tip) return fail(0, "tip_link", "unknown link '" + tip_link + "' in the URDF");

  // the controlled chain: tip up to base
  std::vector<std::string> chain;  // joint names, base -> tip
  for (auto link = tip; link != base; link = link->getParent()) {
    if (!link->getParent())
      return fail(xml.link_line[tip_link], "tip_link",
                  "link '" + tip_link + "' is not below base_link '" + base_link + "'");
    chain.insert(chain.begin(), link->parent_joint->name);
  }
  const std::set<std::string> on_chain(chain.begin(), chain.end());

  // every link below base, parents first
  std::map<std::string, int> index;
  std::deque<urdf::LinkConstSharedPtr> queue{base};
  while (!queue.empty()) {
    const auto link = queue.front();
    queue.pop_front();
    Link l;
    l.name = link->name;
    const int line = xml.link_line[link->name];
    if (link != base) {
      const auto& j = *link->parent_joint;
      const int jline = xml.joint_line[j.name];
      l.parent = index.at(link->getParent()->name);
      l.joint = j.name;
      if (!finitePose(j.parent_to_joint_origin_transform))
        return fail(jline, "joint " + j.name, "origin has a non-finite value");
      l.T_parent_joint = toIsometry(j.parent_to_joint_origin_transform);
      switch (j.type) {
        case urdf::Joint::REVOLUTE: l.joint_type = JointType::kRevolute; break;
        case urdf::Joint::CONTINUOUS: l.joint_type = JointType::kContinuous; break;
        case urdf::Joint::PRISMATIC: l.joint_type = JointType::kPrismatic; break;
        case urdf::Joint::FIXED: l.joint_type = JointType::kFixed; break;
        default:
          return fail(jline, "joint " + j.name,
                      "floating and planar joints are not supported below base_link");
      }
      if (l.joint_type != JointType::kFixed) {
        const Eigen::Vector3d axis(j.axis.x, j.axis.y, j.axis.z);
        if (!axis.allFinite() || axis.norm() < 1e-9)
          return fail(jline, "joint " + j.name, "axis must be a finite non-zero vector");
        l.axis = axis.normalized();
        JointLimits lim;
        lim.name = j.name;
        lim.type = l.joint_type;
        if (l.joint_type == JointType::kContinuous) {
          lim.lower = -std::numeric_limits<double>::infinity();
          lim.upper = std::numeric_limits<double>::infinity();
        } else if (j.limits) {
          lim.lower = j.limits->lower;
          lim.upper = j.limits->upper;
        }
        if (j.limits) lim.velocity = j.limits->velocity;
        if (auto a = xml.acceleration.find(j.name); a != xml.acceleration.end()) lim.acceleration = a->second;
        if (on_chain.count(j.name)) {
          if (l.joint_type != JointType::kContinuous &&
              !(std::isfinite(lim.lower) && std::isfinite(lim.upper) && lim.lower < lim.upper))
            return fail(jline, "joint " + j.name, "needs finite limits with lower < upper");
          if (!(std::isfinite(lim.velocity) && lim.velocity > 0))
            return fail(jline, "joint " + j.name, "needs a velocity limit > 0");
          if (!(std::isfinite(lim.acceleration) && lim.acceleration >= 0))
            return fail(jline, "joint " + j.name, "acceleration limit must be finite and >= 0");
          l.q_index = static_cast<int>(m.limits_.size());
          m.limits_.push_back(lim);
        } else if (auto h = held_joints.find(j.name); h != held_joints.end()) {
          l.held_value = h->second;
          if (l.joint_type != JointType::kContinuous && (h->second < lim.lower || h->second > lim.upper))
            return fail(jline, "held_joints." + j.name,
                        "value " + std::to_string(h->second) + " is outside the joint limits");
        } else {
          // not controlled and not configured: a mimic joint follows its leader, others rest
          // at 0 (or the nearest limit)
          double value = std::min(std::max(0.0, lim.lower), lim.upper);
          if (j.mimic) {
            if (auto lead = held_joints.find(j.mimic->joint_name); lead != held_joints.end())
              value = j.mimic->multiplier * lead->second + j.mimic->offset;
          }
          l.held_value = value;
          m.warnings_.push_back("joint '" + j.name + "' is off the chain and not in held_joints; held at " +
                                std::to_string(value));
        }
      }
    }
    // geometry: collision, else visual
    auto addGeometry = [&](const urdf::GeometrySharedPtr& g, const urdf::Pose& origin, bool collision) {
      if (!g) return true;
      if (!finitePose(origin)) return false;
      LinkGeometry geo;
      geo.collision = collision;
      geo.T_link_geometry = toIsometry(origin);
      switch (g->type) {
        case urdf::Geometry::MESH: {
          const auto& mesh = static_cast<const urdf::Mesh&>(*g);
          geo.kind = LinkGeometry::Kind::kMesh;
          geo.scale = Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z);
          std::string file = mesh.filename;
          if (file.rfind("package://", 0) == 0) {
            const std::string rest = file.substr(10);
            const std::string pkg = rest.substr(0, rest.find('/'));
            const auto root = packages.find(pkg);
            if (root == packages.end()) {
              m.warnings_.push_back("link '" + link->name + "': package '" + pkg +
                                    "' is not mapped (--package " + pkg + "=PATH); mesh " + file);
            } else {
              file = (fs::path(root->second) / rest.substr(pkg.size() + 1)).lexically_normal().string();
            }
          } else if (file.rfind("file://", 0) == 0) {
            file = file.substr(7);
          } else if (!fs::path(file).is_absolute()) {
            file = (fs::path(urdf_path).parent_path() / file).lexically_normal().string();
          }
          geo.mesh_path = file;
          std::error_code ec;
          if (file.rfind("package://", 0) != 0 && !fs::is_regular_file(file, ec))
            m.warnings_.push_back("link '" + link->name + "': " + (collision ? "collision" : "visual") +
                                  " mesh not found: " + file);
          break;
        }
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*g);
          geo.kind = LinkGeometry::Kind::kBox;
          geo.size_m = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& c = static_cast<const urdf::Cylinder&>(*g);
          geo.kind = LinkGeometry::Kind::kCylinder;
          geo.size_m = Eigen::Vector3d(c.radius, c.length, 0);
          break;
        }
        case urdf::Geometry::SPHERE: {
          geo.kind = LinkGeometry::Kind::kSphere;
          geo.size_m = Eigen::Vector3d(static_cast<const urdf::Sphere&>(*g).radius, 0, 0);
          break;
        }
      }
      if (!geo.scale.allFinite() || !geo.size_m.allFinite()) return false;
      l.geometry.push_back(geo);
      return true;
    };
    for (const auto& c : link->collision_array)
      if (c && !addGeometry(c->geometry, c->origin, true))
        return fail(line, "link " + link->name, "collision origin or size has a non-finite value");
    if (l.geometry.empty()) {
      for (const auto& v : link->visual_array)
        if (v && !addGeometry(v->geometry, v->origin, false))
          return fail(line, "link " + link->name, "visual origin or size has a non-finite value");
    }
    index[l.name] = static_cast<int>(m.links_.size());
    m.links_.push_back(std::move(l));
    for (const auto& child : link->child_links) queue.push_back(child);
  }
  m.tip_ = index.at(tip_link);
  return m;
}

int RobotModel::linkIndex(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return -1;
}

std::string RobotModel::checkConfiguration(const Eigen::VectorXd& q, double slack) const {
  if (q.size() != dof())
    return "expected " + std::to_string(dof()) + " joint values, got " + std::to_string(q.size());
  for (int i = 0; i < dof(); ++i) {
    const auto& lim = limits_[static_cast<std::size_t>(i)];
    if (!std::isfinite(q[i])) return "joint " + lim.name + " is not finite";
    if (q[i] < lim.lower - slack || q[i] > lim.upper + slack)
      return "joint " + lim.name + " = " + std::to_string(q[i]) + " is outside [" +
             std::to_string(lim.lower) + ", " + std::to_string(lim.upper) + "]";
  }
  return {};
}

}  // namespace tangent::constraints
