#include "tangent/constraints/sphere_cover.hpp"

#include <gtest/gtest.h>

#include <random>

namespace tangent::constraints {
namespace {

TEST(SphereCover, RandomRoundTripIsExact) {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-0.3, 0.3), r(1e-4, 0.2);
  for (int trial = 0; trial < 100; ++trial) {
    SphereCover c;
    c.robot = trial % 2 ? "fr3" : "iiwa14";
    c.source_urdf = "robots/fr3/fr3.urdf";
    c.source_meshes = "collision";
    c.tolerance_m = r(rng) * 0.01;
    const int links = static_cast<int>(rng() % 9);
    for (int l = 0; l < links; ++l) {
      LinkSpheres ls{"link_" + std::to_string(l), {}};
      const int n = static_cast<int>(rng() % 8);
      for (int s = 0; s < n; ++s) ls.spheres.push_back({{u(rng), u(rng), u(rng)}, r(rng)});
      c.links.push_back(ls);
    }
    const std::string text = writeSphereCover(c);
    const auto back = parseSphereCover(text, "s.yaml");
    ASSERT_TRUE(back.ok()) << back.message() << "\n" << text;
    EXPECT_EQ(back->robot, c.robot);
    EXPECT_EQ(back->source_urdf, c.source_urdf);
    EXPECT_EQ(back->tolerance_m, c.tolerance_m);
    ASSERT_EQ(back->links.size(), c.links.size());
    EXPECT_EQ(back->sphereCount(), c.sphereCount());
    for (std::size_t l = 0; l < c.links.size(); ++l) {
      EXPECT_EQ(back->links[l].link, c.links[l].link);
      for (std::size_t s = 0; s < c.links[l].spheres.size(); ++s) {
        EXPECT_EQ(back->links[l].spheres[s].center_link_m, c.links[l].spheres[s].center_link_m);
        EXPECT_EQ(back->links[l].spheres[s].radius_m, c.links[l].spheres[s].radius_m);
      }
    }
    EXPECT_EQ(writeSphereCover(*back), text);
  }
}

TEST(SphereCover, ReadsTheSampleAndFindsLinks) {
  const auto r = readSphereCover(std::string(TANGENT_SOURCE_DIR) + "/data/samples/spheres_example.yaml");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->robot, "fr3");
  EXPECT_EQ(r->sphereCount(), 4u);
  ASSERT_NE(r->find("fr3_hand"), nullptr);
  EXPECT_DOUBLE_EQ(r->find("fr3_hand")->spheres[1].center_link_m.y(), -0.05);
  EXPECT_EQ(r->find("fr3_link7"), nullptr);
  EXPECT_DOUBLE_EQ(r->tolerance_m, 0.001);
}

}  // namespace
}  // namespace tangent::constraints
