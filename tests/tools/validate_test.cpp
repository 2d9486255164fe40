#include "validate.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

namespace tangent::tools {
namespace {

using ::testing::HasSubstr;

std::string src(const std::string& rel) { return std::string(TANGENT_SOURCE_DIR) + "/" + rel; }

TEST(Validate, AcceptsEverySampleAndNamesItsFormat) {
  const std::pair<const char*, const char*> samples[] = {
      {"data/samples/constraints.yaml", "tangent/constraints"},
      {"data/samples/spheres_example.yaml", "tangent/spheres"},
      {"data/samples/camera.yaml", "tangent/camera"},
      {"data/samples/scene", "tangent/scene"},
      {"data/samples/scene/cam_right_opencv.yaml", "intrinsics"},
      {"data/samples/scene/cam_top_ros.yaml", "intrinsics"},
      {"data/robots/fr3/fr3.yaml", "tangent/robot"},
  };
  for (const auto& [file, format] : samples) {
    std::string kind;
    const auto problems = validateFile(src(file), &kind);
    EXPECT_TRUE(problems.empty()) << file << ": " << joinDiagnostics(problems);
    EXPECT_EQ(kind, format) << file;
  }
}

std::string write(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(Validate, UnknownOrMissingFormatIsOneLine) {
  std::string kind;
  auto p = validateFile(write("v1.yaml", "a: 1\nformat: tangent/nothing\nversion: 1\n"), &kind);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].line, 2);
  EXPECT_THAT(p[0].message, HasSubstr("unknown format 'tangent/nothing'"));
  p = validateFile(write("v2.yaml", "version: 1\n"), &kind);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].key, "format");
}

TEST(Validate, RobotConfigReferencesMustExist) {
  std::string kind;
  const auto p = validateFile(
      write("robot.yaml",
            "format: tangent/robot\nversion: 1\nname: r\nurdf: missing.urdf\n"
            "packages: {pkg: no_such_dir}\nbase_link: a\ntip_link: b\nspheres: none.yaml\n"),
      &kind);
  ASSERT_EQ(p.size(), 3u) << joinDiagnostics(p);
  EXPECT_EQ(p[0].key, "urdf");
  EXPECT_EQ(p[0].line, 4);
  EXPECT_THAT(p[0].message, HasSubstr("URDF not found"));
  EXPECT_EQ(p[1].key, "spheres");
  EXPECT_EQ(p[1].line, 8);
  EXPECT_EQ(p[2].key, "packages.pkg");
  EXPECT_EQ(p[2].line, 5);
}

TEST(Validate, SyntaxErrorsKeepTheirPosition) {
  std::string kind;
  const auto p = validateFile(write("syntax.yaml", "format: tangent/constraints\nversion: [1\n"), &kind);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_THAT(p[0].message, HasSubstr("YAML syntax error"));
  EXPECT_GE(p[0].line, 2);
}

}  // namespace
}  // namespace tangent::tools
