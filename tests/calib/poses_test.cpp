#include "tangent/calib/poses.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace tangent::calib {
namespace {

using ::testing::HasSubstr;

const std::string kHead = "format: tangent/poses\nversion: 1\nposes:\n";
const std::string kIdentity = "[[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 0.3], [0, 0, 0, 1]]";

// the first problem found (the reader reports in document order)
std::string error(const std::string& text) {
  auto r = parsePoses(text, "p.yaml");
  if (r) return "(accepted)";
  return r.error().str();
}

TEST(Poses, RoundTripKeepsNamesAndPoses) {
  RobotPose a, b;
  a.image = "000.png";
  a.T_base_gripper.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  a.T_base_gripper.translation() = Eigen::Vector3d(0.4, -0.1, 0.35);
  b.image = "with space.png";
  auto r = parsePoses(writePoses({a, b}), "p.yaml");
  ASSERT_TRUE(r) << r.message();
  const auto& back = *r;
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
              HasSubstr("p.yaml:5:21: poses[0].T_base_gripper: not a rotation: max |R^T R - I| = 3"));
  EXPECT_THAT(error(kHead + "  - image: a.png\n    T_base_gripper: " + kIdentity + "\n  - image: a.png\n    T_base_gripper: " +
                    kIdentity + "\n"),
              HasSubstr("p.yaml:6:12: poses[1].image: image 'a.png' is listed twice"));
  EXPECT_THAT(error(kHead + "  - T_base_gripper: " + kIdentity + "\n"), HasSubstr("p.yaml:4:5: poses[0].image: missing required key"));
  EXPECT_THAT(error(kHead + "  - image: ../a.png\n    T_base_gripper: " + kIdentity + "\n"),
              HasSubstr("poses[0].image: must be a file name inside the image folder"));
  EXPECT_THAT(error("format: tangent/poses\nversion: 1\nposes: []\n"), HasSubstr("p.yaml:3:8: poses: is empty"));
  EXPECT_THAT(error("format: tangent/poses\nversion: 2\nposes: []\n"), HasSubstr("p.yaml:2:10: version: unsupported version"));
  EXPECT_THAT(error("just text"), HasSubstr("p.yaml:1:1: the document must be a map, got 'just text'"));
  auto missing = readPoses("/no/poses.yaml");
  ASSERT_FALSE(missing);
  EXPECT_THAT(missing.error().str(), HasSubstr("/no/poses.yaml:0:0: cannot open file"));
}

TEST(Poses, EveryProblemIsReportedInOnePass) {
  const auto r = parsePoses(kHead + "  - image: a.png\n    T_base_gripper: [[1, 0, 0, nan], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]\n" +
                                "  - T_base_gripper: " + kIdentity + "\n  - 7\n",
                            "p.yaml");
  ASSERT_FALSE(r);
  ASSERT_EQ(r.errors().size(), 3u) << r.message();
  EXPECT_EQ(r.errors()[0].str(), "p.yaml:5:32: poses[0].T_base_gripper[0][3]: must be a finite number, got 'nan'");
  EXPECT_EQ(r.errors()[1].str(), "p.yaml:6:5: poses[1].image: missing required key");
  EXPECT_EQ(r.errors()[2].str(), "p.yaml:7:5: poses[2]: expected {image: NAME, T_base_gripper: 4x4}");
}

}  // namespace
}  // namespace tangent::calib
