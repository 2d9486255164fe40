#include "tangent/constraints/robot_config.hpp"

#include <gtest/gtest.h>

namespace tangent::constraints {
namespace {

TEST(RobotConfig, ReadsTheBundledFr3Config) {
  const std::string path = std::string(TANGENT_SOURCE_DIR) + "/data/robots/fr3/fr3.yaml";
  const auto r = readRobotConfig(path);
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->name, "fr3");
  EXPECT_EQ(r->base_link, "base");
  EXPECT_EQ(r->tip_link, "fr3_hand_tcp");
  ASSERT_TRUE(r->scene_links);
  EXPECT_EQ(r->scene_links->size(), 7u);
  EXPECT_EQ(r->held_joints.at("fr3_finger_joint1"), 0.04);
  EXPECT_EQ(r->resolve(r->urdf), std::string(TANGENT_SOURCE_DIR) + "/data/robots/fr3/fr3.urdf");
}

TEST(RobotConfig, ResolvesRelativeToTheFileAndKeepsAbsolutePaths) {
  const auto r = parseRobotConfig(
      "format: tangent/robot\nversion: 1\nname: x\nurdf: ../u/x.urdf\n"
      "packages: {drake_models: /opt/models, franka_description: .}\n"
      "base_link: a\ntip_link: b\nspheres: s.yaml\n",
      "/cfg/robots/x.yaml");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->resolve(r->urdf), "/cfg/u/x.urdf");
  EXPECT_EQ(r->resolve(r->packages.at("drake_models")), "/opt/models");
  EXPECT_EQ(r->resolve(r->packages.at("franka_description")), "/cfg/robots/");
  EXPECT_EQ(r->resolve(r->spheres), "/cfg/robots/s.yaml");
  EXPECT_FALSE(r->scene_links);
}

TEST(RobotConfig, RoundTrip) {
  RobotConfig c;
  c.name = "iiwa14";
  c.urdf = "urdf/iiwa 14.urdf";
  c.packages = {{"drake_models", ".."}, {"other", "/abs"}};
  c.base_link = "iiwa_link_0";
  c.tip_link = "iiwa_link_ee";
  c.spheres = "spheres.yaml";
  c.scene_links = std::vector<std::string>{"iiwa_link_3", "iiwa_link_7"};
  c.held_joints = {{"finger", 0.01}};
  const auto back = parseRobotConfig(writeRobotConfig(c), "r.yaml");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back->name, c.name);
  EXPECT_EQ(back->urdf, c.urdf);
  EXPECT_EQ(back->packages, c.packages);
  EXPECT_EQ(back->tip_link, c.tip_link);
  EXPECT_EQ(back->spheres, c.spheres);
  EXPECT_EQ(back->scene_links, c.scene_links);
  EXPECT_EQ(back->held_joints, c.held_joints);
  EXPECT_EQ(writeRobotConfig(*back), writeRobotConfig(c));
}

// Found by fuzz_robot: YAML caps implicit keys at 1024 characters, so a long joint or package
// name written as "key: value" did not read back. Such keys are written as "? key".
TEST(RobotConfig, RoundTripsKeysLongerThanYamlsImplicitKeyLimit) {
  RobotConfig c;
  c.name = "r";
  c.urdf = "r.urdf";
  c.base_link = "a";
  c.tip_link = "b";
  const std::string long_name = std::string(1500, 'w') + "\x0b\xff";
  c.packages = {{long_name, "/p"}, {"short", "."}};
  c.held_joints = {{long_name, 0.04}, {"finger", 0.01}};
  const std::string text = writeRobotConfig(c);
  const auto back = parseRobotConfig(text, "r.yaml");
  ASSERT_TRUE(back.ok()) << back.message();
  EXPECT_EQ(back->packages, c.packages);
  EXPECT_EQ(back->held_joints, c.held_joints);
  EXPECT_EQ(writeRobotConfig(*back), text);
}

}  // namespace
}  // namespace tangent::constraints
