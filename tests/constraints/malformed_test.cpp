// The malformed corpus: every file must be rejected with the pinned line, column, key and reason.
#include <gtest/gtest.h>

#include "../common/case_name.hpp"
#include <gmock/gmock.h>

#include <functional>
#include <string>

#include "tangent/constraints.hpp"

namespace tangent::constraints {
namespace {

struct Case {
  const char* file;
  int line;
  int column;  // 0: not pinned
  const char* key;
  const char* reason;  // substring of the message
};

std::string dir() { return std::string(TANGENT_TEST_DATA_DIR) + "/constraints/testdata/malformed/"; }

Diagnostics readAny(const std::string& path) {
  if (path.find("/spheres_") != std::string::npos) return readSphereCover(path).errors();
  if (path.find("/robot_") != std::string::npos) return readRobotConfig(path).errors();
  return readConstraintSet(path).errors();
}

// readable test names in failures instead of gtest's byte dump
void PrintTo(const Case& c, std::ostream* os) { *os << c.file; }

class Malformed : public ::testing::TestWithParam<Case> {};

TEST_P(Malformed, ReportsLineKeyAndReason) {
  const Case& c = GetParam();
  const Diagnostics errors = readAny(dir() + c.file);
  ASSERT_FALSE(errors.empty()) << c.file << " was accepted";
  // the pinned problem is the first one reported
  const Diagnostic& d = errors.front();
  EXPECT_EQ(d.file, dir() + c.file);
  EXPECT_EQ(d.line, c.line) << d.str();
  if (c.column) {
    EXPECT_EQ(d.column, c.column) << d.str();
  }
  EXPECT_EQ(d.key, c.key) << d.str();
  EXPECT_THAT(d.message, ::testing::HasSubstr(c.reason)) << d.str();
  // the one-line rendering the CLI prints
  EXPECT_EQ(d.str().find('\n'), std::string::npos);
}

const Case kCases[] = {
    {"syntax_error.yaml", 5, 6, "", "YAML syntax error"},
    {"not_a_map.yaml", 1, 1, "", "the document must be a map, got a list"},
    {"empty.yaml", 1, 1, "", "empty document"},
    {"missing_format.yaml", 1, 1, "format", "missing required key"},
    {"wrong_format.yaml", 1, 9, "format", "unknown format 'tangent/spheres'"},
    {"version_future.yaml", 2, 10, "version", "unsupported version 2"},
    {"version_text.yaml", 2, 10, "version", "expected an integer, got 'one'"},
    {"missing_frame.yaml", 1, 1, "frame", "missing required key"},
    {"margin_negative.yaml", 4, 9, "margin", "must be >= 0"},
    {"workspace_min_ge_max.yaml", 6, 8, "workspace.max", "min must be < max on axis y"},
    {"workspace_nan.yaml", 4, 22, "workspace.min[1]", "must be a finite number, got '.nan'"},
    {"plane_normal_not_unit.yaml", 5, 27, "planes[0].normal", "unit length"},
    {"plane_missing_offset.yaml", 5, 5, "planes[0].offset", "missing required key"},
    {"box_rotation_det.yaml", 7, 15, "boxes[0].rotation", "det = -1"},
    {"box_rotation_skewed.yaml", 7, 15, "boxes[0].rotation", "max |R^T R - I| = 0.01"},
    {"box_size_zero.yaml", 8, 11, "boxes[0].size", "every edge length must be > 0"},
    {"box_center_short.yaml", 6, 13, "boxes[0].center", "expected 3 numbers, got 2"},
    {"box_center_text.yaml", 6, 19, "boxes[0].center[1]", "expected a number, got 'abc'"},
    {"box_duplicate_key.yaml", 9, 5, "boxes[0].size", "duplicate key"},
    {"box_duplicate_name.yaml", 9, 11, "boxes[1].name", "duplicate name 'b'"},
    {"box_points_negative.yaml", 9, 13, "boxes[0].points", "must be >= 0"},
    {"box_source_method_unknown.yaml", 12, 22, "boxes[0].source.method", "unknown method 'convex_hull'"},
    {"box_source_consistent_gt_valid.yaml", 16, 31, "boxes[0].source.consistent_depth_share",
     "must be <= valid_depth_share (0.04), got 0.3"},
    {"box_center_inf.yaml", 6, 14, "boxes[0].center[0]", "finite"},
    {"boxes_not_list.yaml", 4, 8, "boxes", "expected a list, got a map"},
    {"box_velocity_overflow.yaml", 9, 16, "boxes[0].velocity[0]", "finite"},
    {"box_missing_size.yaml", 5, 5, "boxes[0].size", "missing required key"},
    {"deep_nesting.yaml", 4, 1, "", "nesting deeper than 64 levels"},
    {"spheres_radius_zero.yaml", 8, 39, "links[0].spheres[1].radius", "must be > 0"},
    {"spheres_missing_links.yaml", 1, 1, "links", "missing required key"},
    {"spheres_duplicate_link.yaml", 7, 11, "links[1].link", "duplicate link 'a'"},
    {"spheres_center_nan.yaml", 7, 22, "links[0].spheres[0].center[1]", "finite"},
    {"robot_missing_urdf.yaml", 1, 1, "urdf", "missing required key"},
    {"robot_tip_is_base.yaml", 6, 11, "tip_link", "must differ from base_link"},
    {"robot_scene_links_not_list.yaml", 7, 14, "scene_links", "expected a list"},
    {"robot_held_joint_text.yaml", 8, 11, "held_joints.finger", "expected a number, got 'open'"},
};

INSTANTIATE_TEST_SUITE_P(Corpus, Malformed, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& param_info) {
                           return tangent::testing::caseName(param_info.param.file);
                         });

TEST(Malformed, ReportsEveryProblemNotOnlyTheFirst) {
  const std::string text =
      "format: tangent/constraints\nversion: 1\nframe: base\nmargin: -1\n"
      "boxes:\n  - {name: a, center: [0, 0], rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], size: [1, 1, 1]}\n"
      "  - {name: b, center: [0, 0, 0], rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]], size: [1, -1, 1]}\n";
  const auto r = parseConstraintSet(text, "x.yaml");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors().size(), 3u) << r.message();
  EXPECT_EQ(r.errors()[0].key, "margin");
  EXPECT_EQ(r.errors()[1].key, "boxes[0].center");
  EXPECT_EQ(r.errors()[1].line, 6);
  EXPECT_EQ(r.errors()[2].key, "boxes[1].size");
  EXPECT_EQ(r.errors()[2].line, 7);
}

TEST(Malformed, MissingFileNamesThePath) {
  const auto r = readConstraintSet("/no/such/dir/c.yaml");
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.errors()[0].file, "/no/such/dir/c.yaml");
  EXPECT_THAT(r.errors()[0].message, ::testing::HasSubstr("cannot open file"));
}

TEST(Malformed, BinaryGarbageIsRejectedNotThrown) {
  const std::string garbage("\x89PNG\r\n\x1a\n\0\0\0\rIHDR", 16);
  const auto r = parseConstraintSet(garbage, "image.png");
  ASSERT_FALSE(r.ok());
  EXPECT_THAT(r.message(), ::testing::HasSubstr("image.png:"));
}

}  // namespace
}  // namespace tangent::constraints
