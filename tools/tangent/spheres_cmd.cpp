#include "spheres_cmd.hpp"

#include <iostream>
#include <memory>
#include <optional>

#include "cli_common.hpp"
#include "robot_cmd.hpp"

#include <assimp/Exporter.hpp>
#include <assimp/material.h>
#include <assimp/scene.h>

#include <array>
#include <cmath>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "tangent/core/yaml_writer.hpp"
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

namespace {

struct Part {
  std::string name;
  TriangleMesh mesh;  // base frame
  std::array<int, 3> rgb;
};

TriangleMesh uvSphere(const Eigen::Vector3d& centre, double radius) {
  TriangleMesh m;
  const int rings = 12, segments = 24;
  for (int i = 0; i <= rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const double th = M_PI * i / rings, ph = 2 * M_PI * j / segments;
      m.vertices.push_back(centre + radius * Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th)));
    }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const int a = i * segments + j, b = i * segments + (j + 1) % segments;
      m.triangles.emplace_back(a, a + segments, b + segments);
      m.triangles.emplace_back(a, b + segments, b);
    }
  return m;
}

std::string plyText(const std::vector<Part>& parts, const std::string& comment) {
  std::size_t nv = 0, nf = 0;
  for (const auto& p : parts) {
    nv += p.mesh.vertices.size();
    nf += p.mesh.triangles.size();
  }
  std::ostringstream out;
  out << "ply\nformat ascii 1.0\ncomment " << comment << "\nelement vertex " << nv
      << "\nproperty float x\nproperty float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
      << "property uchar blue\nelement face " << nf << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& p : parts)
    for (const auto& v : p.mesh.vertices)
      out << static_cast<float>(v.x()) << ' ' << static_cast<float>(v.y()) << ' ' << static_cast<float>(v.z()) << ' '
          << p.rgb[0] << ' ' << p.rgb[1] << ' ' << p.rgb[2] << '\n';
  std::size_t offset = 0;
  for (const auto& p : parts) {
    for (const auto& f : p.mesh.triangles)
      out << "3 " << f[0] + offset << ' ' << f[1] + offset << ' ' << f[2] + offset << '\n';
    offset += p.mesh.vertices.size();
  }
  return out.str();
}

// binary glTF through assimp's exporter: one mesh and one material per part
Diagnostics writeGlb(const std::string& path, const std::vector<Part>& parts) {
  aiScene scene;
  scene.mRootNode = new aiNode("tangent");
  scene.mNumMeshes = scene.mNumMaterials = static_cast<unsigned>(parts.size());
  scene.mMeshes = new aiMesh*[parts.size()];
  scene.mMaterials = new aiMaterial*[parts.size()];
  scene.mRootNode->mNumMeshes = scene.mNumMeshes;
  scene.mRootNode->mMeshes = new unsigned[parts.size()];
  for (std::size_t i = 0; i < parts.size(); ++i) {
    const Part& p = parts[i];
    auto* mesh = new aiMesh;
    mesh->mName = p.name;
    mesh->mMaterialIndex = static_cast<unsigned>(i);
    mesh->mPrimitiveTypes = aiPrimitiveType_TRIANGLE;
    mesh->mNumVertices = static_cast<unsigned>(p.mesh.vertices.size());
    mesh->mVertices = new aiVector3D[mesh->mNumVertices];
    for (unsigned v = 0; v < mesh->mNumVertices; ++v)
      mesh->mVertices[v] = aiVector3D(static_cast<float>(p.mesh.vertices[v].x()), static_cast<float>(p.mesh.vertices[v].y()),
                                      static_cast<float>(p.mesh.vertices[v].z()));
    mesh->mNumFaces = static_cast<unsigned>(p.mesh.triangles.size());
    mesh->mFaces = new aiFace[mesh->mNumFaces];
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      mesh->mFaces[f].mNumIndices = 3;
      mesh->mFaces[f].mIndices = new unsigned[3];
      for (int k = 0; k < 3; ++k) mesh->mFaces[f].mIndices[k] = static_cast<unsigned>(p.mesh.triangles[f][k]);
    }
    scene.mMeshes[i] = mesh;
    auto* material = new aiMaterial;
    const aiColor4D colour(p.rgb[0] / 255.f, p.rgb[1] / 255.f, p.rgb[2] / 255.f, p.name.rfind("spheres", 0) == 0 ? 0.45f : 1.f);
    material->AddProperty(&colour, 1, AI_MATKEY_COLOR_DIFFUSE);
    material->AddProperty(&colour, 1, AI_MATKEY_BASE_COLOR);
    const aiString name(p.name);
    material->AddProperty(&name, AI_MATKEY_NAME);
    scene.mMaterials[i] = material;
    scene.mRootNode->mMeshes[i] = static_cast<unsigned>(i);
  }
  Assimp::Exporter exporter;
  const std::string tmp = path + ".tmp";
  if (exporter.Export(&scene, "glb2", tmp) != AI_SUCCESS) {
    std::remove(tmp.c_str());
    return {{path, 0, 0, "--view", std::string("cannot write GLB: ") + exporter.GetErrorString()}};
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) return {{path, 0, 0, "--view", "cannot write GLB"}};
  return {};
}

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

bool isViewFile(const std::string& path) { return endsWith(path, ".ply") || endsWith(path, ".glb"); }

Diagnostics writeCoverView(const std::string& path, const RobotModel& model, const SphereCover& cover,
                           const Eigen::VectorXd& q) {
  if (!isViewFile(path)) return {{path, 0, 0, "--view", "the picture must be a .ply or .glb file"}};
  Kinematics kin(model);
  kin.update(q);
  std::vector<Part> parts;
  std::vector<std::string> ignored;
  for (const auto& link : model.links()) {
    if (link.geometry.empty() || !cover.find(link.name)) continue;
    auto mesh = linkMesh(link, &ignored);
    if (!mesh) return mesh.errors();
    Part part{"mesh " + link.name, {}, {170, 170, 170}};
    part.mesh.append(*mesh, kin.T_base_link(model.linkIndex(link.name)));
    parts.push_back(std::move(part));
  }
  // spheres, one colour per link
  const int palette[8][3] = {{230, 25, 75}, {60, 180, 75}, {0, 130, 200}, {245, 130, 48},
                             {145, 30, 180}, {70, 240, 240}, {240, 50, 230}, {210, 245, 60}};
  int colour = 0;
  for (const auto& ls : cover.links) {
    const int li = model.linkIndex(ls.link);
    const auto* c = palette[colour++ % 8];
    Part part{"spheres " + ls.link, {}, {c[0], c[1], c[2]}};
    for (const auto& s : ls.spheres) part.mesh.append(uvSphere(kin.pointInBase(li, s.center_link_m), s.radius_m));
    parts.push_back(std::move(part));
  }
  if (endsWith(path, ".glb")) return writeGlb(path, parts);
  return detail::writeTextFileAtomic(path, plyText(parts, "tangent sphere cover of " + cover.robot));
}


// ---- the `spheres` command

namespace {

void addSpheresCommand(CLI::App& app) {
  auto* spheres = app.add_subcommand("spheres", "Sphere cover of the robot's link meshes (collision, else visual)");
  struct Args {
    std::string spheres_robot, spheres_out, view_path, check_path, tip_link;
    std::vector<std::string> spheres_links, spheres_packages;
    tangent::constraints::SphereFitOptions fit_options;
  };
  auto a = std::make_shared<Args>();
  spheres->add_option("ROBOT", a->spheres_robot, "robot config (tangent/robot YAML) or URDF")->required();
  auto* out_opt = spheres->add_option("-o,--output", a->spheres_out, "sphere cover YAML to write");
  auto* check_opt = spheres->add_option(
      "--check", a->check_path,
      "instead of fitting, score an existing cover: our YAML, or a URDF with <collision><sphere> elements");
  out_opt->excludes(check_opt);
  spheres->add_option("--links", a->spheres_links, "links to cover (default: every link with geometry)")->delimiter(',');
  spheres->add_option("--max-spheres-per-link", a->fit_options.max_spheres_per_link, "upper bound per link")
      ->check(CLI::Range(1, 64))->capture_default_str();
  spheres->add_option("--max-spheres", a->fit_options.max_spheres_total, "upper bound for the whole robot")
      ->check(CLI::Range(1, 4096))->capture_default_str();
  spheres->add_option("--tolerance", a->fit_options.tolerance_m, "coverage tolerance of the check (m)")
      ->check(finiteRange(0.0, 0.1))->capture_default_str();
  spheres->add_option("--max-edge", a->fit_options.max_edge_m, "mesh subdivision edge (m)")
      ->check(finiteRange(1e-4, 0.1))->capture_default_str();
  spheres->add_option("--package", a->spheres_packages, "package:// root as NAME=PATH (repeatable)");
  spheres->add_option("--tip-link", a->tip_link, "last link of the chain, for a URDF that branches");
  spheres->add_option("--view", a->view_path, "also write a picture of meshes and spheres, .glb or .ply (mid-range pose)");
  spheres->callback([a] {
    // refuse a bad picture name before minutes of work, not after
    if (!a->view_path.empty() && !isViewFile(a->view_path))
      fail("--view " + a->view_path + ": the picture must be a .ply or .glb file");
    std::map<std::string, std::string> packages;
    for (const auto& spec : a->spheres_packages) {
      std::string why;
      if (!parsePackage(spec, &packages, &why)) fail(why);
    }
    auto loaded = loadRobot(a->spheres_robot, packages, "", "", a->tip_link, /*use_config_spheres=*/false);
    if (!loaded) fail(loaded.errors().front().str());
    const auto& model = loaded->model;
    if (!a->check_path.empty()) {
      const bool urdf = a->check_path.size() > 5 && a->check_path.substr(a->check_path.size() - 5) == ".urdf";
      auto cover = urdf ? tangent::constraints::coverFromUrdfSpheres(a->check_path)
                        : tangent::constraints::readSphereCover(a->check_path);
      if (!cover) fail(cover.errors().front().str());
      auto scored = tangent::constraints::scoreCover(model, *cover, a->fit_options);
      if (!scored) fail(scored.errors().front().str());
      printCoverTable(*scored, a->fit_options.tolerance_m, std::cout);
      return;
    }
    if (a->spheres_out.empty()) fail("give -o FILE (or --check COVER)");
    a->fit_options.links = a->spheres_links;
    std::optional<Progress> progress;  // the link count is known once fitting starts
    a->fit_options.progress = [&progress](int done, int total, const std::string& link) {
      if (!progress) progress.emplace(total);
      progress->step(done, "fitted " + link);
    };
    auto fit = tangent::constraints::fitRobot(model, a->fit_options);
    progress.reset();
    if (!fit) fail(fit.errors().front().str());
    for (const auto& w : fit->warnings) std::cerr << "warning: " << w << '\n';
    printCoverTable(fit->stats, a->fit_options.tolerance_m, std::cout);
    if (auto errors = tangent::constraints::saveSphereCover(fit->cover, a->spheres_out); !errors.empty())
      fail(errors.front().str());
    std::cout << "wrote " << a->spheres_out << '\n';
    if (!a->view_path.empty()) {
      Eigen::VectorXd q(model.dof());
      for (int i = 0; i < model.dof(); ++i) {
        const auto& l = model.limits()[static_cast<std::size_t>(i)];
        q[i] = std::isfinite(l.lower + l.upper) ? (l.lower + l.upper) / 2 : 0.0;
      }
      if (auto errors = writeCoverView(a->view_path, model, fit->cover, q); !errors.empty())
        fail(errors.front().str());
      std::cout << "wrote " << a->view_path << '\n';
    }
  });
}

[[maybe_unused]] const bool registered = registerCommand("spheres", addSpheresCommand);

}  // namespace

}  // namespace tangent::tools
