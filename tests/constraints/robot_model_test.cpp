#include "tangent/constraints/robot_model.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../common/paths.hpp"

#include <filesystem>
#include <fstream>

namespace tangent::constraints {
namespace {

using ::testing::HasSubstr;

using tangent::testing::shared;

std::string write(const std::string& name, const std::string& text) { return tangent::testing::writeTemp(name, text); }

const char* kTwoLinks = R"(<robot name="r">
  <link name="a"/>
  <link name="b"/>
  <joint name="j" type="revolute">
    <parent link="a"/><child link="b"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" velocity="2" effort="1"/>
  </joint>
</robot>
)";

TEST(RobotModel, LoadsFr3WithLimitsFromTheUrdf) {
  RobotConfig c;
  c.urdf = shared("robots/fr3/resources/fr3/fr3.urdf");
  c.packages = {{"franka_description", shared("robots/fr3/resources/fr3")}};
  c.base_link = "base";
  c.tip_link = "fr3_hand_tcp";
  c.held_joints = {{"fr3_finger_joint1", 0.04}};
  const auto m = RobotModel::load(c);
  ASSERT_TRUE(m.ok()) << m.message();
  ASSERT_EQ(m->dof(), 7);
  EXPECT_EQ(m->limits()[3].lower, -3.0421);
  EXPECT_EQ(m->limits()[3].upper, -0.1518);
  EXPECT_EQ(m->limits()[5].velocity, 4.18);
  const Link& link1 = m->links()[static_cast<std::size_t>(m->linkIndex("fr3_link1"))];
  ASSERT_EQ(link1.geometry.size(), 1u);
  EXPECT_TRUE(link1.geometry[0].collision);
  EXPECT_EQ(link1.geometry[0].mesh_path,
            std::filesystem::path(shared("robots/fr3/resources/fr3/meshes/robot_arms/fr3/collision/link1.stl"))
                .lexically_normal()
                .string());
  // the mimic finger follows the held leader
  const Link& right = m->links()[static_cast<std::size_t>(m->linkIndex("fr3_rightfinger"))];
  EXPECT_EQ(right.held_value, 0.04);
}

TEST(RobotModel, IgnoresDrakeAttributesButKeepsTheAcceleration) {
  const auto m = RobotModel::loadUrdf(shared("robots/iiwa14/iiwa_description/urdf/iiwa14_mesh_collision.urdf"),
                                      "base", "iiwa_link_ee",
                                      {{"drake_models", shared("robots/iiwa14")}});
  ASSERT_TRUE(m.ok()) << m.message();
  EXPECT_EQ(m->dof(), 7);
  EXPECT_DOUBLE_EQ(m->limits()[0].acceleration, 8.57);
  EXPECT_DOUBLE_EQ(m->limits()[6].upper, 3.05432619099);
  const Link& l3 = m->links()[static_cast<std::size_t>(m->linkIndex("iiwa_link_3"))];
  ASSERT_FALSE(l3.geometry.empty());
  EXPECT_THAT(l3.geometry[0].mesh_path, HasSubstr("meshes/iiwa14/collision/link_3.obj"));
  for (const auto& w : m->warnings()) EXPECT_THAT(w, ::testing::Not(HasSubstr("collision mesh not found"))) << w;
}

TEST(RobotModel, UnmappedPackageIsAWarningNotAnError) {
  const auto m = RobotModel::loadUrdf(shared("robots/fr3/resources/fr3/fr3.urdf"), "base", "fr3_hand_tcp");
  ASSERT_TRUE(m.ok()) << m.message();
  ASSERT_FALSE(m->warnings().empty());
  EXPECT_THAT(m->warnings()[0], HasSubstr("--package franka_description=PATH"));
}

TEST(RobotModel, DefaultChainRunsFromTheRootToTheOnlyLeaf) {
  const auto m = RobotModel::loadUrdf(write("two.urdf", kTwoLinks));
  ASSERT_TRUE(m.ok()) << m.message();
  EXPECT_EQ(m->links()[static_cast<std::size_t>(m->tipLink())].name, "b");
  EXPECT_EQ(m->dof(), 1);
}

TEST(RobotModel, BadInputIsOneLineNamingFileAndElement) {
  struct Case {
    std::string name, text, base, tip, key, reason;
    int line;
  };
  std::string nan_origin = kTwoLinks;
  nan_origin.replace(nan_origin.find("0 0 0.1"), 7, "0 nan 0.1");
  std::string no_velocity = kTwoLinks;
  no_velocity.replace(no_velocity.find(" velocity=\"2\""), 13, "");
  std::string loop = kTwoLinks;
  loop.replace(loop.find("</robot>"), 8,
               "<joint name=\"k\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint>\n</robot>");
  const Case cases[] = {
      {"badxml.urdf", "<robot name=\"r\">\n  <link name=\"a\">\n</robot>\n", "", "", "", "bad XML", 3},
      {"notrobot.urdf", "<sdf/>\n", "", "", "", "root element must be <robot>", 1},
      {"unknown_tip.urdf", kTwoLinks, "a", "c", "tip_link", "unknown link 'c'", 0},
      {"tip_above.urdf", kTwoLinks, "b", "a", "tip_link", "is not below base_link 'b'", 2},
      {"nan.urdf", nan_origin, "", "", "", "joint 'j': origin xyz has a non-finite value 'nan'", 6},
      {"novel.urdf", no_velocity, "", "", "", "invalid URDF: joint limit: no velocity", 0},
      {"loop.urdf", loop, "", "", "", "kinematic loop through link 'a'", 10},
  };
  for (const Case& c : cases) {
    const std::string path = write(c.name, c.text);
    const auto m = RobotModel::loadUrdf(path, c.base, c.tip);
    ASSERT_FALSE(m.ok()) << c.name;
    ASSERT_EQ(m.errors().size(), 1u) << c.name;
    const Diagnostic& d = m.errors()[0];
    EXPECT_EQ(d.file, path) << c.name;
    EXPECT_EQ(d.key, c.key) << c.name << ": " << d.str();
    EXPECT_EQ(d.line, c.line) << c.name << ": " << d.str();
    EXPECT_THAT(d.message, HasSubstr(c.reason)) << c.name;
    EXPECT_EQ(d.str().find('\n'), std::string::npos);
  }
  const auto missing = RobotModel::loadUrdf("/no/such.urdf");
  ASSERT_FALSE(missing.ok());
  EXPECT_THAT(missing.message(), HasSubstr("/no/such.urdf:0:0: cannot open file"));
}

TEST(RobotModel, HeldValueOutsideTheLimitsIsRefused) {
  const auto m = RobotModel::loadUrdf(shared("robots/fr3/resources/fr3/fr3.urdf"), "base", "fr3_hand_tcp",
                                      {}, {{"fr3_finger_joint1", 0.5}});
  ASSERT_FALSE(m.ok());
  EXPECT_EQ(m.errors()[0].key, "held_joints.fr3_finger_joint1");
}

TEST(RobotModel, CheckConfigurationNamesTheJoint) {
  const auto m = RobotModel::loadUrdf(write("two.urdf", kTwoLinks));
  ASSERT_TRUE(m.ok());
  EXPECT_EQ(m->checkConfiguration(Eigen::VectorXd::Constant(1, 0.5)), "");
  EXPECT_THAT(m->checkConfiguration(Eigen::VectorXd::Zero(2)), HasSubstr("expected 1 joint values, got 2"));
  EXPECT_THAT(m->checkConfiguration(Eigen::VectorXd::Constant(1, 1.5)), HasSubstr("joint j = 1.5"));
  EXPECT_THAT(m->checkConfiguration(Eigen::VectorXd::Constant(1, NAN)), HasSubstr("not finite"));
}

}  // namespace
}  // namespace tangent::constraints
