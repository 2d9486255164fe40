#include "tangent/calib/poses.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace tangent::calib {
namespace {

using ::testing::HasSubstr;

const std::string kHead = "format: tangent/poses\nversion: 1\nposes:\n";
const std::string kIdentity = "[[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0.3], [0, 0, 0, 1]]";

std::string error(const std::string& text) {
  auto r = parsePoses(text, "p.yaml");
  if (std::holds_alternative<std::vector<RobotPose>>(r)) return "(accepted)";
  return std::get<FileError>(r).str();
}

TEST(Poses, RoundTripKeepsNamesAndPoses) {
  RobotPose a, b;
  a.image = "000.png";
  a.T_base_gripper.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  a.T_base_gripper.translation() = Eigen::Vector3d(0.4, -0.1, 0.35);
  b.image = "with space.png";
  auto r = parsePoses(writePoses({a, b}), "p.yaml");
  ASSERT_TRUE(std::holds_alternative<std::vector<RobotPose>>(r)) << std::get<FileError>(r).str();
  const auto& back = std::get<std::vector<RobotPose>>(r);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[0].image, "000.png");
  EXPECT_EQ(back[1].image, "with space.png");
  EXPECT_TRUE(back[0].T_base_gripper.isApprox(a.T_base_gripper, 1e-15));
  EXPECT_EQ(back[0].line, 4);
  EXPECT_EQ(back[1].line, 6);
}

TEST(Poses, MalformedFilesNameLineAndKey) {
  EXPECT_THAT(error(kHead + "  - image: a.png\n    T_base_gripper: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n"),
              HasSubstr("p.yaml:5:21: poses[0].T_base_gripper: expected 4 rows of 4 numbers"));
  EXPECT_THAT(error(kHead + "  - image: a.png\n    T_base_gripper: [[1, 0, 0, nan], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"),
              HasSubstr("p.yaml:5:32: poses[0].T_base_gripper[0][3]: must be a finite number"));
  EXPECT_THAT(error(kHead + "  - image: a.png\n    T_base_gripper: [[2, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n"),
              HasSubstr("poses[0].T_base_gripper: rotation block is not a rotation"));
  EXPECT_THAT(error(kHead + "  - image: a.png\n    T_base_gripper: " + kIdentity + "\n  - image: a.png\n    T_base_gripper: " +
                    kIdentity + "\n"),
              HasSubstr("p.yaml:6:12: poses[1].image: image 'a.png' is listed twice"));
  EXPECT_THAT(error(kHead + "  - T_base_gripper: " + kIdentity + "\n"), HasSubstr("p.yaml:4:5: poses[0].image: missing required key"));
  EXPECT_THAT(error(kHead + "  - image: ../a.png\n    T_base_gripper: " + kIdentity + "\n"),
              HasSubstr("poses[0].image: must be a file name inside the image folder"));
  EXPECT_THAT(error("format: tangent/poses\nversion: 1\nposes: []\n"), HasSubstr("p.yaml:3:8: poses: is empty"));
  EXPECT_THAT(error("format: tangent/poses\nversion: 2\nposes: []\n"), HasSubstr("p.yaml:2:10: version: unsupported version"));
  EXPECT_THAT(error("just text"), HasSubstr("p.yaml:1:1: expected a YAML map"));
  auto missing = readPoses("/no/poses.yaml");
  ASSERT_TRUE(std::holds_alternative<FileError>(missing));
  EXPECT_THAT(std::get<FileError>(missing).str(), HasSubstr("/no/poses.yaml:0:0: cannot open file"));
}

}  // namespace
}  // namespace tangent::calib
