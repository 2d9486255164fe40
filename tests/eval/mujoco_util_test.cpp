#include "mujoco_util.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace tangent::eval {
namespace {

const std::string kSingle = std::string(TANGENT_SOURCE_DIR) + "/../shared/sim/air_hockey/iiwas/single.xml";

TEST(MujocoUtil, LoadsTheChallengeScene) {
  auto model = loadModel(kSingle);
  ASSERT_TRUE(model) << joinDiagnostics(model.errors());
  EXPECT_EQ((*model)->nq, 12);
  EXPECT_EQ((*model)->nu, 9);
  Diagnostics missing;
  EXPECT_GE(jointId(model->get(), "iiwa_1/joint_7", kSingle, &missing), 0);
  EXPECT_GE(bodyId(model->get(), "iiwa_1/striker_joint_link", kSingle, &missing), 0);
  EXPECT_GE(geomId(model->get(), "puck", kSingle, &missing), 0);
  EXPECT_GE(actuatorId(model->get(), "iiwa_1/joint_1", kSingle, &missing), 0);
  EXPECT_TRUE(missing.empty());
  EXPECT_EQ(jointId(model->get(), "iiwa_1/joint_8", kSingle, &missing), -1);
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing.front().str(), kSingle + ":0:0: no joint named iiwa_1/joint_8");
}

TEST(MujocoUtil, NamesTheFileWhenItCannotLoad) {
  auto missing = loadModel("/no/scene.xml");
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.errors().front().str(), "/no/scene.xml:0:0: cannot read the MuJoCo model");
  const auto path = (std::filesystem::temp_directory_path() / "tangent_bad_model.xml").string();
  std::ofstream(path) << "<mujoco><worldbody><body><geom type=\"nonsense\"/></body></worldbody></mujoco>";
  auto bad = loadModel(path);
  ASSERT_FALSE(bad);
  EXPECT_NE(bad.errors().front().str().find(path + ":0:0: MuJoCo cannot load it: "), std::string::npos)
      << bad.errors().front().str();
}

}  // namespace
}  // namespace tangent::eval
