#include "tangent/constraints/mesh.hpp"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <cmath>
#include <filesystem>
#include <map>
#include <tuple>

namespace tangent::constraints {

void TriangleMesh::append(const TriangleMesh& other, const Eigen::Isometry3d& T) {
  const int offset = static_cast<int>(vertices.size());
  for (const auto& v : other.vertices) vertices.push_back(T * v);
  for (const auto& t : other.triangles) triangles.push_back(t.array() + offset);
}

double TriangleMesh::area() const {
  double a = 0;
  for (const auto& t : triangles)
    a += 0.5 * (vertices[static_cast<std::size_t>(t[1])] - vertices[static_cast<std::size_t>(t[0])])
                   .cross(vertices[static_cast<std::size_t>(t[2])] - vertices[static_cast<std::size_t>(t[0])])
                   .norm();
  return a;
}

double TriangleMesh::volume() const {
  double v = 0;
  for (const auto& t : triangles)
    v += vertices[static_cast<std::size_t>(t[0])].dot(
             vertices[static_cast<std::size_t>(t[1])].cross(vertices[static_cast<std::size_t>(t[2])])) /
         6.0;
  return std::abs(v);
}

int TriangleMesh::openEdges() const {
  // merge coincident vertices first: STL and unindexed OBJ repeat them per triangle
  std::map<std::tuple<long long, long long, long long>, int> ids;
  std::vector<int> id(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const auto key = std::make_tuple(std::llround(vertices[i].x() * 1e9), std::llround(vertices[i].y() * 1e9),
                                     std::llround(vertices[i].z() * 1e9));
    id[i] = ids.emplace(key, static_cast<int>(ids.size())).first->second;
  }
  std::map<std::pair<int, int>, int> uses;
  for (const auto& t : triangles)
    for (int e = 0; e < 3; ++e) {
      int a = id[static_cast<std::size_t>(t[e])], b = id[static_cast<std::size_t>(t[(e + 1) % 3])];
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      ++uses[{a, b}];
    }
  int open = 0;
  for (const auto& [edge, n] : uses)
    if (n == 1) ++open;
  return open;
}

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v);
  return box;
}

Result<TriangleMesh> loadMesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return Diagnostics{{path, 0, 0, "", "mesh file not found"}};
  Assimp::Importer importer;
  // drop point and line primitives; keep everything as triangles in one coordinate frame
  importer.SetPropertyInteger(AI_CONFIG_PP_SBP_REMOVE, aiPrimitiveType_POINT | aiPrimitiveType_LINE);
  // URDF takes mesh coordinates as authored in the link frame; assimp would otherwise rotate a
  // Z_UP Collada file into its own Y-up convention. Collada <unit> scaling is still applied.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_SortByPType |
                aiProcess_JoinIdenticalVertices);
  if (!scene || (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE))
    return Diagnostics{{path, 0, 0, "", std::string("cannot read mesh: ") + importer.GetErrorString()}};
  TriangleMesh mesh;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* am = scene->mMeshes[m];
    const int offset = static_cast<int>(mesh.vertices.size());
    for (unsigned v = 0; v < am->mNumVertices; ++v)
      mesh.vertices.emplace_back(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z);
    for (unsigned f = 0; f < am->mNumFaces; ++f) {
      const aiFace& face = am->mFaces[f];
      if (face.mNumIndices != 3) continue;
      mesh.triangles.emplace_back(offset + static_cast<int>(face.mIndices[0]), offset + static_cast<int>(face.mIndices[1]),
                                  offset + static_cast<int>(face.mIndices[2]));
    }
  }
  if (mesh.triangles.empty()) return Diagnostics{{path, 0, 0, "", "mesh has no triangles"}};
  for (const auto& v : mesh.vertices)
    if (!v.allFinite()) return Diagnostics{{path, 0, 0, "", "mesh has a non-finite vertex"}};
  return mesh;
}

TriangleMesh primitiveMesh(const LinkGeometry& g) {
  TriangleMesh m;
  using V = Eigen::Vector3d;
  using T = Eigen::Vector3i;
  switch (g.kind) {
    case LinkGeometry::Kind::kBox: {
      const V h = g.size_m / 2;
      for (int i = 0; i < 8; ++i) m.vertices.emplace_back(i & 1 ? h.x() : -h.x(), i & 2 ? h.y() : -h.y(), i & 4 ? h.z() : -h.z());
      const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
      for (const auto& t : f) m.triangles.emplace_back(t[0], t[1], t[2]);
      break;
    }
    case LinkGeometry::Kind::kCylinder: {
      const int n = 32;
      // circumscribed polygon: its flat sides touch the true circle, so it contains the cylinder
      const double r = g.size_m.x() / std::cos(M_PI / n), h = g.size_m.y() / 2;
      m.vertices = {V(0, 0, -h), V(0, 0, h)};
      for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * i / n;
        m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), -h);
        m.vertices.emplace_back(r * std::cos(a), r * std::sin(a), h);
      }
      for (int i = 0; i < n; ++i) {
        const int b0 = 2 + 2 * i, t0 = b0 + 1, b1 = 2 + 2 * ((i + 1) % n), t1 = b1 + 1;
        m.triangles.push_back(T(0, b1, b0));
        m.triangles.push_back(T(1, t0, t1));
        m.triangles.push_back(T(b0, b1, t1));
        m.triangles.push_back(T(b0, t1, t0));
      }
      break;
    }
    case LinkGeometry::Kind::kSphere: {
      // icosahedron subdivided twice, scaled out so every face lies outside the true sphere
      const double p = (1 + std::sqrt(5.0)) / 2;
      m.vertices = {V(-1, p, 0), V(1, p, 0), V(-1, -p, 0), V(1, -p, 0), V(0, -1, p), V(0, 1, p),
                    V(0, -1, -p), V(0, 1, -p), V(p, 0, -1), V(p, 0, 1), V(-p, 0, -1), V(-p, 0, 1)};
      const int f[20][3] = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                            {11, 10, 2}, {10, 7, 6}, {7, 1, 8},  {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                            {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
      for (const auto& t : f) m.triangles.emplace_back(t[0], t[1], t[2]);
      for (auto& v : m.vertices) v.normalize();
      for (int level = 0; level < 2; ++level) {
        std::vector<T> next;
        for (const auto& t : m.triangles) {
          int mid[3];
          for (int e = 0; e < 3; ++e) {
            mid[e] = static_cast<int>(m.vertices.size());
            m.vertices.push_back((m.vertices[static_cast<std::size_t>(t[e])] + m.vertices[static_cast<std::size_t>(t[(e + 1) % 3])]).normalized());
          }
          next.push_back(T(t[0], mid[0], mid[2]));
          next.push_back(T(t[1], mid[1], mid[0]));
          next.push_back(T(t[2], mid[2], mid[1]));
          next.push_back(T(mid[0], mid[1], mid[2]));
        }
        m.triangles = next;
      }
      // the closest a face comes to the centre is at its centroid direction; scale so that is >= r
      double inner = 1;
      for (const auto& t : m.triangles) {
        const V a = m.vertices[static_cast<std::size_t>(t[0])], b = m.vertices[static_cast<std::size_t>(t[1])],
                c = m.vertices[static_cast<std::size_t>(t[2])];
        const V n = (b - a).cross(c - a).normalized();
        inner = std::min(inner, std::abs(n.dot(a)));
      }
      for (auto& v : m.vertices) v *= g.size_m.x() / inner;
      break;
    }
    case LinkGeometry::Kind::kMesh:
      break;
  }
  return m;
}

Result<TriangleMesh> linkMesh(const Link& link, std::vector<std::string>* warnings) {
  TriangleMesh out;
  for (const auto& g : link.geometry) {
    TriangleMesh part;
    if (g.kind == LinkGeometry::Kind::kMesh) {
      auto loaded = loadMesh(g.mesh_path);
      if (!loaded) {
        Diagnostics errors = loaded.errors();
        for (auto& d : errors) d.key = "link " + link.name;
        return errors;
      }
      part = std::move(loaded).value();
      for (auto& v : part.vertices) v = v.cwiseProduct(g.scale);
    } else {
      part = primitiveMesh(g);
    }
    out.append(part, g.T_link_geometry);
  }
  if (out.triangles.empty())
    return Diagnostics{{"", 0, 0, "link " + link.name, "has no collision or visual geometry"}};
  const double size = out.bounds().diagonal().norm();
  if (size > 2.0 && warnings)
    warnings->push_back("link '" + link.name + "': mesh is " + std::to_string(size) +
                        " m across; is it in millimetres? (use <mesh scale=\"0.001 0.001 0.001\">)");
  return out;
}

}  // namespace tangent::constraints
