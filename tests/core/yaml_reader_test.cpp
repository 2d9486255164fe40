#include "tangent/core/yaml_reader.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace tangent::detail {
namespace {

using ::testing::HasSubstr;

struct Fixture {
  Diagnostics errors;
  YamlReader r{"t.yaml", &errors};
};

TEST(YamlReader, NumbersAreFiniteAndStrict) {
  Fixture f;
  auto root = f.r.parse("a: 1.5\nb: +2\nc: -.inf\nd: 1e999\ne: 0x10\nf: '3'\ng: [1, 2]\n");
  ASSERT_TRUE(root);
  EXPECT_EQ(*f.r.number(f.r.required(*root, "a")), 1.5);
  EXPECT_EQ(*f.r.number(f.r.required(*root, "b")), 2.0);
  EXPECT_FALSE(f.r.number(f.r.required(*root, "c")));
  EXPECT_FALSE(f.r.number(f.r.required(*root, "d")));
  EXPECT_FALSE(f.r.number(f.r.required(*root, "e")));
  EXPECT_EQ(*f.r.number(f.r.required(*root, "f")), 3.0);
  EXPECT_FALSE(f.r.number(f.r.required(*root, "g")));
  ASSERT_EQ(f.errors.size(), 4u);
  EXPECT_EQ(f.errors[0].key, "c");
  EXPECT_THAT(f.errors[0].message, HasSubstr("finite"));
  EXPECT_EQ(f.errors[2].line, 5);
  EXPECT_EQ(f.errors[3].message, "expected a number, got a list");
}

TEST(YamlReader, MissingKeyIsReportedAtItsParentOnce) {
  Fixture f;
  auto root = f.r.parse("outer:\n  inner: 1\n");
  ASSERT_TRUE(root);
  const YamlNode outer = f.r.required(*root, "outer");
  EXPECT_FALSE(f.r.number(f.r.required(outer, "missing")));
  ASSERT_EQ(f.errors.size(), 1u);
  EXPECT_EQ(f.errors[0].key, "outer.missing");
  EXPECT_EQ(f.errors[0].line, 2);
  EXPECT_EQ(f.errors[0].message, "missing required key");
}

TEST(YamlReader, KeyWithoutValueIsReported) {
  Fixture f;
  auto root = f.r.parse("name:\nother: 1\n");
  ASSERT_TRUE(root);
  EXPECT_FALSE(f.r.string(f.r.required(*root, "name")));
  ASSERT_EQ(f.errors.size(), 1u);
  EXPECT_EQ(f.errors[0].message, "expected a string, got nothing");
}

TEST(YamlReader, RotationChecksOrthonormalityAndHandedness) {
  Fixture f;
  auto root = f.r.parse(
      "good: [[0, -1, 0], [1, 0, 0], [0, 0, 1]]\n"
      "nearly: [[1, 0, 0], [0, 1, 0], [0, 0, 1.0000000001]]\n"
      "mirror: [[-1, 0, 0], [0, 1, 0], [0, 0, 1]]\n"
      "scaled: [[1.001, 0, 0], [0, 1, 0], [0, 0, 1]]\n"
      "ragged: [[1, 0, 0], [0, 1], [0, 0, 1]]\n");
  ASSERT_TRUE(root);
  EXPECT_TRUE(f.r.rotation(f.r.required(*root, "good")));
  EXPECT_TRUE(f.r.rotation(f.r.required(*root, "nearly")));  // within 1e-6
  EXPECT_FALSE(f.r.rotation(f.r.required(*root, "mirror")));
  EXPECT_FALSE(f.r.rotation(f.r.required(*root, "scaled")));
  EXPECT_FALSE(f.r.rotation(f.r.required(*root, "ragged")));
  ASSERT_EQ(f.errors.size(), 3u);
  EXPECT_THAT(f.errors[0].message, HasSubstr("det = -1"));
  EXPECT_THAT(f.errors[1].message, HasSubstr("max |R^T R - I|"));
  EXPECT_EQ(f.errors[2].key, "ragged[1]");
}

TEST(YamlReader, TransformNeedsARigidLastRow) {
  Fixture f;
  auto root = f.r.parse(
      "ok: [[1, 0, 0, 0.5], [0, 1, 0, 0], [0, 0, 1, 1], [0, 0, 0, 1]]\n"
      "projective: [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0.1, 1]]\n");
  ASSERT_TRUE(root);
  auto T = f.r.transform(f.r.required(*root, "ok"));
  ASSERT_TRUE(T);
  EXPECT_EQ(T->translation(), Eigen::Vector3d(0.5, 0, 1));
  EXPECT_FALSE(f.r.transform(f.r.required(*root, "projective")));
  ASSERT_EQ(f.errors.size(), 1u);
  EXPECT_EQ(f.errors[0].line, 2);
}

TEST(YamlReader, DeepNestingIsRefusedBeforeParsing) {
  for (const std::string& text : {"a: " + std::string(100000, '['),
                                  "a:\n" + std::string(5000, ' ') + "b: 1\n",
                                  std::string(3000, '-') + " x\n"}) {
    Fixture f;
    EXPECT_FALSE(f.r.parse(text));
    ASSERT_EQ(f.errors.size(), 1u);
    EXPECT_THAT(f.errors[0].message, HasSubstr("deeper"));
  }
}

TEST(YamlReader, BracketsInsideQuotesAndCommentsDoNotCount) {
  Fixture f;
  const std::string text = "a: \"" + std::string(100, '[') + "\"\n# " + std::string(100, '{') +
                           "\nb: '" + std::string(100, '[') + "'\n";
  EXPECT_TRUE(f.r.parse(text)) << joinDiagnostics(f.errors);
}

TEST(YamlReader, DuplicateKeysAreReportedWithTheirLine) {
  Fixture f;
  auto root = f.r.parse("a: 1\nb: 2\na: 3\n");
  ASSERT_TRUE(root);
  ASSERT_EQ(f.errors.size(), 1u);
  EXPECT_EQ(f.errors[0].key, "a");
  EXPECT_EQ(f.errors[0].line, 3);
  EXPECT_EQ(f.errors[0].message, "duplicate key");
}

TEST(YamlReader, HeaderChecksFormatAndVersion) {
  {
    Fixture f;
    auto root = f.r.parse("format: tangent/x\nversion: 1\n");
    EXPECT_TRUE(f.r.header(*root, "tangent/x", 1));
    EXPECT_TRUE(f.errors.empty());
  }
  {
    Fixture f;
    auto root = f.r.parse("format: tangent/y\nversion: 0\n");
    EXPECT_FALSE(f.r.header(*root, "tangent/x", 1));
    ASSERT_EQ(f.errors.size(), 2u);
    EXPECT_EQ(f.errors[0].key, "format");
    EXPECT_EQ(f.errors[1].key, "version");
  }
}

TEST(YamlReader, DiagnosticRendersAsOneLine) {
  const Diagnostic d{"a/b.yaml", 3, 7, "boxes[1].size", "must be > 0"};
  EXPECT_EQ(d.str(), "a/b.yaml:3:7: boxes[1].size: must be > 0");
  const Diagnostic whole{"c.yaml", 1, 1, "", "empty document"};
  EXPECT_EQ(whole.str(), "c.yaml:1:1: empty document");
}

}  // namespace
}  // namespace tangent::detail
