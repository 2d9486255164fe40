// The bundled robots' sphere covers are golden files: regenerating them with the current code
// (the command in data/robots/README.md) must give the same spheres, within 1e-9 m.
#include <gtest/gtest.h>

#include "tangent/constraints/robot_config.hpp"
#include "tangent/constraints/sphere_fitter.hpp"

namespace tangent::constraints {
namespace {

class BundledCover : public ::testing::TestWithParam<const char*> {};

TEST_P(BundledCover, RegeneratesTheGoldenFile) {
  const std::string dir = std::string(TANGENT_SOURCE_DIR) + "/data/robots/" + GetParam() + "/";
  const auto config = readRobotConfig(dir + GetParam() + ".yaml");
  ASSERT_TRUE(config.ok()) << config.message();
  const auto golden = readSphereCover(config->resolve(config->spheres));
  ASSERT_TRUE(golden.ok()) << golden.message();
  const auto model = RobotModel::load(*config);
  ASSERT_TRUE(model.ok()) << model.message();
  SphereFitOptions options;  // the defaults the README command uses
  const auto fit = fitRobot(*model, options);
  ASSERT_TRUE(fit.ok()) << fit.message();
  ASSERT_EQ(fit->cover.links.size(), golden->links.size());
  for (std::size_t l = 0; l < golden->links.size(); ++l) {
    const auto &a = fit->cover.links[l], &b = golden->links[l];
    EXPECT_EQ(a.link, b.link);
    ASSERT_EQ(a.spheres.size(), b.spheres.size()) << a.link;
    for (std::size_t s = 0; s < a.spheres.size(); ++s) {
      EXPECT_NEAR((a.spheres[s].center_link_m - b.spheres[s].center_link_m).norm(), 0, 1e-9) << a.link;
      EXPECT_NEAR(a.spheres[s].radius_m, b.spheres[s].radius_m, 1e-9) << a.link;
    }
  }
  // and the golden cover itself covers the bundled meshes (checked anew, not read from the file)
  for (const auto& ls : golden->links) {
    const auto mesh = linkMesh(model->links()[static_cast<std::size_t>(model->linkIndex(ls.link))], nullptr);
    ASSERT_TRUE(mesh.ok());
    LinkFitStats stats;
    checkCover(*mesh, ls.spheres, 0.0, &stats);
    EXPECT_EQ(stats.coverage, 1.0) << ls.link;
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, BundledCover, ::testing::Values("fr3", "iiwa14"));

}  // namespace
}  // namespace tangent::constraints
