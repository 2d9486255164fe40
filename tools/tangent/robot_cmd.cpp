#include "robot_cmd.hpp"

#include <iostream>
#include <memory>

#include "cli_common.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "tangent/core/yaml_writer.hpp"
#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/robot_config.hpp"

namespace tangent::tools {

using namespace tangent::constraints;

Result<LoadedRobot> loadRobot(const std::string& robot, const std::map<std::string, std::string>& packages,
                              const std::string& spheres_path, const std::string& base_link,
                              const std::string& tip_link, bool use_config_spheres) {
  const bool is_urdf = robot.size() > 5 && (robot.substr(robot.size() - 5) == ".urdf" ||
                                            robot.substr(robot.size() - 4) == ".xml");
  std::optional<Result<RobotModel>> model;
  std::string spheres = spheres_path;
  if (is_urdf) {
    model.emplace(RobotModel::loadUrdf(robot, base_link, tip_link, packages));
  } else {
    auto config = readRobotConfig(robot);
    if (!config) return config.errors();
    if (!base_link.empty()) config.value().base_link = base_link;
    if (!tip_link.empty()) config.value().tip_link = tip_link;
    model.emplace(RobotModel::load(*config, packages));
    if (use_config_spheres && spheres.empty() && !config->spheres.empty()) spheres = config->resolve(config->spheres);
  }
  if (!model->ok()) return model->errors();
  LoadedRobot out{std::move(*model).value(), std::nullopt};
  if (!spheres.empty()) {
    auto cover = readSphereCover(spheres);
    if (!cover) return cover.errors();
    for (const auto& l : cover->links)
      if (out.model.linkIndex(l.link) < 0)
        return Diagnostics{{spheres, 0, 0, "links", "link '" + l.link + "' is not in the robot model"}};
    out.spheres = std::move(cover).value();
  }
  return out;
}

bool parsePackage(const std::string& spec, std::map<std::string, std::string>* out, std::string* why) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size()) {
    *why = "--package expects NAME=PATH, got '" + spec + "'";
    return false;
  }
  (*out)[spec.substr(0, eq)] = spec.substr(eq + 1);
  return true;
}

std::optional<Eigen::VectorXd> parseJointList(const std::string& text, std::string* why) {
  std::vector<double> values;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(',', start);
    if (end == std::string::npos) end = text.size();
    std::string item = text.substr(start, end - start);
    while (!item.empty() && item.front() == ' ') item.erase(0, 1);
    while (!item.empty() && item.back() == ' ') item.pop_back();
    double v = 0;
    auto [ptr, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (item.empty() || ec != std::errc() || ptr != item.data() + item.size() || !std::isfinite(v)) {
      *why = "--q entry " + std::to_string(values.size() + 1) + " ('" + item + "') is not a finite number";
      return std::nullopt;
    }
    values.push_back(v);
    start = end + 1;
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

namespace {
std::string fmt(double v, const char* f = "%.6g") {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}
}  // namespace

void printInfo(const LoadedRobot& r, std::ostream& out) {
  const RobotModel& m = r.model;
  out << "robot " << m.name() << " (" << m.urdfPath() << ")\n";
  out << "chain " << m.links().front().name << " -> " << m.links()[static_cast<std::size_t>(m.tipLink())].name
      << ", " << m.dof() << " joints\n\n";
  out << "  #  joint                      type        lower [rad|m]  upper [rad|m]  velocity  acceleration\n";
  for (int i = 0; i < m.dof(); ++i) {
    const auto& l = m.limits()[static_cast<std::size_t>(i)];
    char line[200];
    std::snprintf(line, sizeof line, "  %-2d %-26s %-11s %13.4f  %13.4f  %8.4f  %s\n", i, l.name.c_str(),
                  toString(l.type), l.lower, l.upper, l.velocity,
                  l.acceleration > 0 ? fmt(l.acceleration, "%.4f").c_str() : "-");
    out << line;
  }
  out << "\n  link                       parent                     joint                      geometry   spheres\n";
  for (const auto& l : m.links()) {
    std::string geo = "-";
    if (!l.geometry.empty()) geo = std::to_string(l.geometry.size()) + (l.geometry[0].collision ? " coll" : " vis");
    std::string spheres = "-";
    if (r.spheres) {
      const auto* s = r.spheres->find(l.name);
      spheres = s ? std::to_string(s->spheres.size()) : "0";
    }
    char line[240];
    std::snprintf(line, sizeof line, "  %-26s %-26s %-26s %-10s %s\n", l.name.c_str(),
                  l.parent >= 0 ? m.links()[static_cast<std::size_t>(l.parent)].name.c_str() : "-",
                  l.joint.empty() ? "-" : l.joint.c_str(), geo.c_str(), spheres.c_str());
    out << line;
  }
  if (r.spheres) out << "\nspheres: " << r.spheres->sphereCount() << " in total\n";
  for (const auto& w : m.warnings()) out << "warning: " << w << '\n';
}

void printFk(const LoadedRobot& r, const Eigen::VectorXd& q, bool json, std::ostream& out) {
  const RobotModel& m = r.model;
  Kinematics kin(m);
  kin.update(q);
  auto vec = [](const Eigen::Vector3d& v) {
    return "[" + fmt(v.x(), "%.9g") + ", " + fmt(v.y(), "%.9g") + ", " + fmt(v.z(), "%.9g") + "]";
  };
  if (json) {
    out << "{\"robot\": \"" << m.name() << "\", \"frame\": \"" << m.links().front().name << "\", \"q\": [";
    for (int i = 0; i < q.size(); ++i) out << (i ? ", " : "") << fmt(q[i], "%.17g");
    out << "],\n \"links\": [";
    for (std::size_t i = 0; i < m.links().size(); ++i) {
      const auto& T = kin.T_base_link(static_cast<int>(i));
      const Eigen::Quaterniond qr(T.linear());
      out << (i ? ",\n  " : "\n  ") << "{\"link\": \"" << m.links()[i].name << "\", \"position\": "
          << vec(T.translation()) << ", \"quaternion_wxyz\": [" << fmt(qr.w(), "%.9g") << ", "
          << fmt(qr.x(), "%.9g") << ", " << fmt(qr.y(), "%.9g") << ", " << fmt(qr.z(), "%.9g") << "]}";
    }
    out << "]";
    if (r.spheres) {
      out << ",\n \"spheres\": [";
      bool first = true;
      for (const auto& l : r.spheres->links) {
        const int li = m.linkIndex(l.link);
        for (const auto& s : l.spheres) {
          out << (first ? "\n  " : ",\n  ") << "{\"link\": \"" << l.link << "\", \"center\": "
              << vec(kin.pointInBase(li, s.center_link_m)) << ", \"radius\": " << fmt(s.radius_m, "%.9g") << "}";
          first = false;
        }
      }
      out << "]";
    }
    out << "}\n";
    return;
  }
  out << "link poses in " << m.links().front().name << " (position m, rotation as roll-pitch-yaw rad)\n";
  for (std::size_t i = 0; i < m.links().size(); ++i) {
    const auto& T = kin.T_base_link(static_cast<int>(i));
    const Eigen::Vector3d rpy = T.linear().eulerAngles(2, 1, 0).reverse();
    char line[200];
    std::snprintf(line, sizeof line, "  %-26s  % .6f % .6f % .6f   % .4f % .4f % .4f\n", m.links()[i].name.c_str(),
                  T.translation().x(), T.translation().y(), T.translation().z(), rpy.x(), rpy.y(), rpy.z());
    out << line;
  }
  if (r.spheres) {
    out << "sphere centres in " << m.links().front().name << " (m)\n";
    for (const auto& l : r.spheres->links) {
      const int li = m.linkIndex(l.link);
      for (const auto& s : l.spheres) {
        const Eigen::Vector3d c = kin.pointInBase(li, s.center_link_m);
        char line[200];
        std::snprintf(line, sizeof line, "  %-26s  % .6f % .6f % .6f   r %.4f\n", l.link.c_str(), c.x(), c.y(), c.z(),
                      s.radius_m);
        out << line;
      }
    }
  }
}

}  // namespace tangent::tools

namespace tangent::tools {

bool Capsule::contains(const Eigen::Vector3d& p, double slack) const {
  const Eigen::Vector3d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm() <= radius_m + slack;
}

Capsule enclosingCapsule(const TriangleMesh& mesh) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices) mean += v;
  mean /= static_cast<double>(mesh.vertices.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& v : mesh.vertices) cov += (v - mean) * (v - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Eigen::Vector3d u = eig.eigenvectors().col(2);
  if (u[0] + 1e-3 * u[1] + 1e-6 * u[2] < 0) u = -u;  // deterministic sign
  // the axis passes through the centre of the points' cross-section bounding circle
  double r = 0;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d d = v - mean;
    r = std::max(r, (d - d.dot(u) * u).norm());
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& v : mesh.vertices) {
    const Eigen::Vector3d d = v - mean;
    const double t = d.dot(u), radial = (d - t * u).norm();
    const double reach = std::sqrt(std::max(0.0, r * r - radial * radial));
    lo = std::min(lo, t + reach);
    hi = std::max(hi, t - reach);
  }
  if (lo > hi) lo = hi = (lo + hi) / 2;
  Capsule c{mean + lo * u, mean + hi * u, std::nextafter(r, 1.0)};
  return c;
}

TriangleMesh capsuleMesh(const Capsule& c, int segments, int rings) {
  // local frame: z along the segment
  Eigen::Vector3d z = c.b - c.a;
  const double len = z.norm();
  z = len > 0 ? Eigen::Vector3d(z / len) : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x = z.unitOrthogonal(), y = z.cross(x);
  // facets lie inside their circumscribing sphere by at most cos(half angle) per direction
  const double scale = 1.0 / (std::cos(M_PI / segments) * std::cos(M_PI / (4 * rings)));
  const double R = c.radius_m * scale;
  TriangleMesh m;
  auto ringAt = [&](const Eigen::Vector3d& centre, double polar) {  // polar in [0, pi]
    for (int s = 0; s < segments; ++s) {
      const double az = 2 * M_PI * s / segments;
      m.vertices.push_back(centre + R * (std::sin(polar) * (std::cos(az) * x + std::sin(az) * y) + std::cos(polar) * z));
    }
  };
  m.vertices.push_back(c.b + R * z);  // top pole
  for (int i = 1; i <= rings; ++i) ringAt(c.b, M_PI / 2 * i / rings);
  for (int i = 0; i < rings; ++i) ringAt(c.a, M_PI / 2 + M_PI / 2 * i / rings);
  m.vertices.push_back(c.a - R * z);  // bottom pole
  const int total_rings = 2 * rings;
  const int bottom = static_cast<int>(m.vertices.size()) - 1;
  for (int s = 0; s < segments; ++s) m.triangles.emplace_back(0, 1 + s, 1 + (s + 1) % segments);
  for (int r = 0; r + 1 < total_rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const int p = 1 + r * segments + s, q = 1 + r * segments + (s + 1) % segments;
      m.triangles.emplace_back(p, p + segments, q + segments);
      m.triangles.emplace_back(p, q + segments, q);
    }
  const int last = 1 + (total_rings - 1) * segments;
  for (int s = 0; s < segments; ++s) m.triangles.emplace_back(bottom, last + (s + 1) % segments, last + s);
  return m;
}

std::string toObj(const TriangleMesh& mesh, const std::string& comment) {
  std::ostringstream out;
  out.precision(9);
  out << "# " << comment << "\n";
  for (const auto& v : mesh.vertices) out << "v " << v.x() << ' ' << v.y() << ' ' << v.z() << '\n';
  for (const auto& t : mesh.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
  return out.str();
}

Result<std::map<std::string, std::string>> simplifyRobot(const RobotModel& model, const std::string& dir,
                                                         std::ostream& out) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Diagnostics{{dir, 0, 0, "-o", "cannot create folder: " + ec.message()}};
  std::map<std::string, std::string> written;
  for (const auto& link : model.links()) {
    if (link.geometry.empty()) continue;
    std::vector<std::string> warnings;
    auto mesh = linkMesh(link, &warnings);
    if (!mesh) return mesh.errors();
    const Capsule c = enclosingCapsule(*mesh);
    const TriangleMesh capsule = capsuleMesh(c);
    const std::string path = (std::filesystem::path(dir) / (link.name + ".obj")).string();
    char line[200];
    std::snprintf(line, sizeof line, "capsule around %s: r = %.4f m, length = %.4f m (tangent robot simplify)",
                  link.name.c_str(), c.radius_m, (c.b - c.a).norm());
    if (auto e = detail::writeTextFileAtomic(path, toObj(capsule, line)); !e.empty()) return e;
    out << line << '\n';
    written[link.name] = path;
  }
  return written;
}


// ---- the `robot` command group: info, fk, simplify

namespace {

void addRobotCommand(CLI::App& app) {
  auto* robot = app.add_subcommand("robot", "Inspect a robot model (a robot config YAML or a URDF)");
  robot->require_subcommand(1);
  struct Args {
    std::string robot_path, spheres_path, q_text, base_link, tip_link, simplify_dir;
    std::vector<std::string> package_specs;
    bool json = false;
  };
  auto a = std::make_shared<Args>();
  auto common = [a](CLI::App* sub) {
    sub->add_option("ROBOT", a->robot_path, "robot config (tangent/robot YAML) or URDF")->required();
    sub->add_option("--package", a->package_specs, "package:// root as NAME=PATH (repeatable)");
    sub->add_option("--spheres", a->spheres_path, "sphere cover to use instead of the config's");
    sub->add_option("--base-link", a->base_link, "first link of the chain (default: config, or the URDF root)");
    sub->add_option("--tip-link", a->tip_link, "last link of the chain (default: config, or the only leaf)");
  };
  auto load = [a]() {
    std::map<std::string, std::string> packages;
    for (const auto& spec : a->package_specs) {
      std::string why;
      if (!parsePackage(spec, &packages, &why)) fail(why);
    }
    auto loaded = loadRobot(a->robot_path, packages, a->spheres_path, a->base_link, a->tip_link);
    if (!loaded) {
      for (const auto& d : loaded.errors()) std::cerr << "tangent: error: " << d.str() << '\n';
      throw CLI::RuntimeError(1);
    }
    return std::move(loaded).value();
  };
  auto* info = robot->add_subcommand("info", "Joints, limits, links, geometry and sphere counts");
  common(info);
  info->callback([load] { printInfo(load(), std::cout); });
  auto* fk = robot->add_subcommand("fk", "Link poses and sphere centres in the base frame at a configuration");
  common(fk);
  fk->add_option("--q", a->q_text, "joint positions \"q1,...,qn\" (rad or m)")->required();
  fk->add_flag("--json", a->json, "machine-readable output");
  fk->callback([a, load] {
    const auto r = load();
    std::string why;
    const auto q = parseJointList(a->q_text, &why);
    if (!q) fail(why);
    why = r.model.checkConfiguration(*q);
    if (!why.empty()) fail("--q: " + why);
    printFk(r, *q, a->json, std::cout);
  });

  auto* simplify = robot->add_subcommand(
      "simplify", "Write one closed capsule mesh (OBJ, link frame) per link, enclosing its collision mesh");
  common(simplify);
  simplify->add_option("-o,--output", a->simplify_dir, "folder for <link>.obj")->required();
  simplify->callback([a, load] {
    const auto r = load();
    auto written = simplifyRobot(r.model, a->simplify_dir, std::cout);
    if (!written) fail(written.errors().front().str());
  });
}

[[maybe_unused]] const bool registered = registerCommand("robot", addRobotCommand);

}  // namespace

}  // namespace tangent::tools
