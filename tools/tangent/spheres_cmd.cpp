#include "spheres_cmd.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

#include "tangent/constraints/detail/yaml_writer.hpp"
#include "tangent/constraints/kinematics.hpp"

namespace tangent::tools {

using namespace tangent::constraints;

void printCoverTable(const std::vector<LinkCoverStats>& stats, double tolerance_m, std::ostream& out) {
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %7s %9s %10s %9s %13s %13s %7s\n", "link", "spheres", "triangles",
                "coverage", "max gap", "union [cm3]", "mesh [cm3]", "excess");
  out << line;
  double uv = 0, mv = 0;
  int n = 0;
  for (const auto& s : stats) {
    std::snprintf(line, sizeof line, "%-22s %7d %9d %9.4f%% %6.2f mm %13.1f %13.1f %7.3f\n", s.link.c_str(), s.spheres,
                  s.triangles, 100 * s.coverage, 1e3 * s.max_gap_m, 1e6 * s.union_volume_m3, 1e6 * s.mesh_volume_m3,
                  s.excess_ratio());
    out << line;
    uv += s.union_volume_m3;
    mv += s.mesh_volume_m3;
    n += s.spheres;
  }
  std::snprintf(line, sizeof line, "%-22s %7d %9s %10s %9s %13.1f %13.1f %7.3f\n", "robot", n, "", "", "", 1e6 * uv,
                1e6 * mv, mv > 0 ? uv / mv : 0.0);
  out << line;
  std::snprintf(line, sizeof line, "(coverage: check samples within %.2f mm of the union; max gap > 0 is outside)\n",
                1e3 * tolerance_m);
  out << line;
}

Diagnostics writeCoverPly(const std::string& path, const RobotModel& model, const SphereCover& cover,
                          const Eigen::VectorXd& q) {
  if (path.size() < 4 || path.substr(path.size() - 4) != ".ply")
    return {{path, 0, 0, "--view", "only .ply output is supported"}};
  Kinematics kin(model);
  kin.update(q);
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> colours;
  std::vector<Eigen::Vector3i> faces;
  std::vector<std::string> ignored;
  for (const auto& link : model.links()) {
    if (link.geometry.empty() || !cover.find(link.name)) continue;
    auto mesh = linkMesh(link, &ignored);
    if (!mesh) return mesh.errors();
    const int offset = static_cast<int>(vertices.size());
    for (const auto& v : mesh->vertices) {
      vertices.push_back(kin.pointInBase(model.linkIndex(link.name), v));
      colours.push_back({170, 170, 170});
    }
    for (const auto& t : mesh->triangles) faces.push_back(t.array() + offset);
  }
  // spheres as UV spheres, one colour per link
  const int palette[8][3] = {{230, 25, 75}, {60, 180, 75}, {0, 130, 200}, {245, 130, 48},
                             {145, 30, 180}, {70, 240, 240}, {240, 50, 230}, {210, 245, 60}};
  int colour = 0;
  for (const auto& ls : cover.links) {
    const int li = model.linkIndex(ls.link);
    const auto* c = palette[colour++ % 8];
    for (const auto& s : ls.spheres) {
      const Eigen::Vector3d centre = kin.pointInBase(li, s.center_link_m);
      const int rings = 12, segments = 24;
      const int offset = static_cast<int>(vertices.size());
      for (int i = 0; i <= rings; ++i)
        for (int j = 0; j < segments; ++j) {
          const double th = M_PI * i / rings, ph = 2 * M_PI * j / segments;
          vertices.push_back(centre + s.radius_m * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
          colours.push_back({c[0], c[1], c[2]});
        }
      for (int i = 0; i < rings; ++i)
        for (int j = 0; j < segments; ++j) {
          const int a = offset + i * segments + j, b = offset + i * segments + (j + 1) % segments;
          faces.push_back(Eigen::Vector3i(a, a + segments, b + segments));
          faces.push_back(Eigen::Vector3i(a, b + segments, b));
        }
    }
  }
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment tangent sphere cover of " << cover.robot << "\nelement vertex " << vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
      << "property uchar blue\nelement face " << faces.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < vertices.size(); ++i)
    out << static_cast<float>(vertices[i].x()) << ' ' << static_cast<float>(vertices[i].y()) << ' '
        << static_cast<float>(vertices[i].z()) << ' ' << colours[i][0] << ' ' << colours[i][1] << ' ' << colours[i][2] << '\n';
  for (const auto& f : faces) out << "3 " << f[0] << ' ' << f[1] << ' ' << f[2] << '\n';
  return detail::writeTextFileAtomic(path, out.str());
}

}  // namespace tangent::tools
