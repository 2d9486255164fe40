#include "tangent/constraints/mesh.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../common/paths.hpp"

#include <fstream>

namespace tangent::constraints {
namespace {

using ::testing::HasSubstr;

using tangent::testing::shared;

std::string write(const std::string& name, const std::string& text) { return tangent::testing::writeTemp(name, text); }

TEST(Mesh, ReadsStlAndObjFromTheRealRobots) {
  const auto stl = loadMesh(shared("robots/fr3/resources/fr3/meshes/robot_arms/fr3/collision/link0.stl"));
  ASSERT_TRUE(stl.ok()) << stl.message();
  EXPECT_EQ(stl->triangles.size(), 374u);
  EXPECT_EQ(stl->openEdges(), 16);  // as SOURCE.md says
  const auto obj = loadMesh(shared("robots/iiwa14/iiwa_description/meshes/iiwa14/collision/link_1.obj"));
  ASSERT_TRUE(obj.ok()) << obj.message();
  EXPECT_EQ(obj->triangles.size(), 3616u);
  EXPECT_EQ(obj->openEdges(), 0);
  EXPECT_GT(obj->volume(), 3e-3);
  EXPECT_LT(obj->volume(), 5e-3);
}

TEST(Mesh, ReadsGltfVisualMeshes) {
  const auto gltf = loadMesh(shared("robots/iiwa14/iiwa_description/meshes/iiwa14/visual/link_1.gltf"));
  ASSERT_TRUE(gltf.ok()) << gltf.message();
  EXPECT_GT(gltf->triangles.size(), 100u);
  EXPECT_LT(gltf->bounds().diagonal().norm(), 1.0);  // metres, not millimetres
}

TEST(Mesh, ColladaUnitsApplyAndTheAxesStayAsAuthored) {
  // a tetrahedron authored in millimetres, Z_UP: it must come out in metres, z still up
  const auto dae = loadMesh(std::string(TANGENT_TEST_DATA_DIR) + "/constraints/testdata/tetra_mm_zup.dae");
  ASSERT_TRUE(dae.ok()) << dae.message();
  EXPECT_EQ(dae->triangles.size(), 4u);
  EXPECT_NEAR(dae->bounds().max().z(), 0.1, 1e-7);  // assimp stores floats
  EXPECT_NEAR(dae->bounds().min().z(), 0.0, 1e-9);
  EXPECT_NEAR(dae->volume(), 0.1 * 0.1 * 0.1 / 6, 1e-9);
  EXPECT_EQ(dae->openEdges(), 0);
}

TEST(Mesh, PrimitivesAreClosedAndContainTheTrueShape) {
  LinkGeometry box;
  box.kind = LinkGeometry::Kind::kBox;
  box.size_m = Eigen::Vector3d(0.1, 0.2, 0.3);
  const TriangleMesh b = primitiveMesh(box);
  EXPECT_EQ(b.openEdges(), 0);
  EXPECT_NEAR(b.volume(), 0.006, 1e-12);
  EXPECT_NEAR(b.area(), 2 * (0.02 + 0.03 + 0.06), 1e-12);
  LinkGeometry cyl;
  cyl.kind = LinkGeometry::Kind::kCylinder;
  cyl.size_m = Eigen::Vector3d(0.05, 0.4, 0);
  const TriangleMesh c = primitiveMesh(cyl);
  EXPECT_EQ(c.openEdges(), 0);
  EXPECT_GE(c.volume(), M_PI * 0.05 * 0.05 * 0.4);  // circumscribed
  EXPECT_LT(c.volume(), 1.01 * M_PI * 0.05 * 0.05 * 0.4);
  LinkGeometry sph;
  sph.kind = LinkGeometry::Kind::kSphere;
  sph.size_m = Eigen::Vector3d(0.1, 0, 0);
  const TriangleMesh s = primitiveMesh(sph);
  EXPECT_EQ(s.openEdges(), 0);
  EXPECT_GE(s.volume(), 4.0 / 3 * M_PI * 1e-3);
  EXPECT_LT(s.volume(), 1.05 * 4.0 / 3 * M_PI * 1e-3);
}

TEST(Mesh, BadFilesAreErrorsNamingThePath) {
  const auto missing = loadMesh("/no/such/mesh.stl");
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.message(), HasSubstr("/no/such/mesh.stl:0:0: mesh file not found"));
  const std::string garbage = write("garbage.stl", "solid x\n this is not an stl\n");
  const auto bad = loadMesh(garbage);
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.message(), HasSubstr(garbage));
  const std::string empty = write("empty.obj", "# no faces\nv 0 0 0\nv 1 0 0\n");
  const auto none = loadMesh(empty);
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.message(), HasSubstr("empty.obj"));
}

TEST(Mesh, MillimetreMeshesAreFlagged) {
  const std::string obj = write("mm.obj", "v 0 0 0\nv 300 0 0\nv 0 300 0\nv 0 0 300\nf 1 2 3\nf 1 2 4\nf 1 3 4\nf 2 3 4\n");
  Link link;
  link.name = "big";
  LinkGeometry g;
  g.mesh_path = obj;
  link.geometry.push_back(g);
  std::vector<std::string> warnings;
  const auto m = linkMesh(link, &warnings);
  ASSERT_TRUE(m.ok()) << m.message();
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_THAT(warnings[0], HasSubstr("millimetres"));
  // the URDF scale is applied
  link.geometry[0].scale = Eigen::Vector3d::Constant(0.001);
  warnings.clear();
  const auto scaled = linkMesh(link, &warnings);
  ASSERT_TRUE(scaled.ok());
  EXPECT_TRUE(warnings.empty());
  EXPECT_NEAR(scaled->bounds().max().x(), 0.3, 1e-12);
}

TEST(Mesh, LinkWithoutGeometryIsAnError) {
  Link link;
  link.name = "empty_link";
  const auto m = linkMesh(link, nullptr);
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.errors()[0].key, "link empty_link");
}

}  // namespace
}  // namespace tangent::constraints
