// The expensive sphere-fitter tests: full covers of real robots and of a primitive. Labelled
// `heavy`: the sanitizer run skips them (minutes under ASan), the normal suite runs them.
#include "tangent/constraints/sphere_fitter.hpp"

#include <gtest/gtest.h>

#include "../common/real_robots.hpp"

namespace tangent::constraints {
namespace {

using tangent::testing::shared;
using tangent::testing::Target;
using tangent::testing::targets;


TEST(SphereFitter, CoverOfAPrimitiveContainsEverySurfacePoint) {
  LinkGeometry cyl;
  cyl.kind = LinkGeometry::Kind::kCylinder;
  cyl.size_m = Eigen::Vector3d(0.05, 0.4, 0);
  const TriangleMesh mesh = primitiveMesh(cyl);
  const auto series = fitMeshSeries(mesh, 8, 0.01);
  ASSERT_EQ(series.size(), 8u);
  for (int k : {1, 2, 4, 8}) {
    const auto& spheres = series[static_cast<std::size_t>(k - 1)];
    ASSERT_FALSE(spheres.empty());
    EXPECT_LE(static_cast<int>(spheres.size()), k);
    LinkFitStats stats;
    checkCover(mesh, spheres, 0.0, &stats, 50000);
    EXPECT_EQ(stats.coverage, 1.0) << k;
    EXPECT_LE(stats.max_gap_m, 0.0) << k;
  }
  // more spheres hug a long cylinder tighter
  const double v1 = unionVolume(series[0], 0.002), v8 = unionVolume(series[7], 0.002);
  EXPECT_LT(v8, 0.5 * v1);
  EXPECT_LT(v8, 2.0 * mesh.volume());
}

class RealRobotCover : public ::testing::TestWithParam<Target> {};

// issue targets: full coverage at 1 mm with at most 64 spheres and a whole-robot excess <= 2.0,
// deterministic to the byte
TEST_P(RealRobotCover, MeetsTheTargetsAndIsDeterministic) {
  const Target& t = GetParam();
  const auto model = RobotModel::loadUrdf(t.urdf, "", t.tip, t.packages);
  ASSERT_TRUE(model.ok()) << model.message();
  SphereFitOptions options;
  options.links = t.links;
  const auto fit = fitRobot(*model, options);
  ASSERT_TRUE(fit.ok()) << fit.message();
  ASSERT_EQ(fit->stats.size(), t.links.size());
  double uv = 0, mv = 0;
  for (const auto& s : fit->stats) {
    EXPECT_EQ(s.coverage, 1.0) << s.link;
    EXPECT_LE(s.max_gap_m, options.tolerance_m) << s.link;
    uv += s.union_volume_m3;
    mv += s.mesh_volume_m3;
  }
  EXPECT_LE(fit->cover.sphereCount(), 64u);
  EXPECT_LE(uv / mv, 2.0) << t.label;
  // every link mesh, checked independently here with a different sampler seed density
  for (std::size_t l = 0; l < t.links.size(); ++l) {
    const Link& link = model->links()[static_cast<std::size_t>(model->linkIndex(t.links[l]))];
    const auto mesh = linkMesh(link, nullptr);
    ASSERT_TRUE(mesh.ok());
    for (const auto& v : mesh->vertices) {
      double gap = std::numeric_limits<double>::infinity();
      for (const auto& s : fit->cover.links[l].spheres) gap = std::min(gap, (v - s.center_link_m).norm() - s.radius_m);
      ASSERT_LE(gap, 0.0) << t.links[l];
    }
  }
  const auto again = fitRobot(*model, options);
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(writeSphereCover(again->cover), writeSphereCover(fit->cover));
  // the report survives the YAML round trip
  const auto back = parseSphereCover(writeSphereCover(fit->cover), "s.yaml");
  ASSERT_TRUE(back.ok()) << back.message();
  ASSERT_EQ(back->stats.size(), fit->stats.size());
  EXPECT_EQ(back->stats[0].union_volume_m3, fit->stats[0].union_volume_m3);
}

INSTANTIATE_TEST_SUITE_P(Robots, RealRobotCover, ::testing::ValuesIn(targets()),
                         [](const ::testing::TestParamInfo<Target>& p) { return std::string(p.param.label); });

}  // namespace
}  // namespace tangent::constraints
