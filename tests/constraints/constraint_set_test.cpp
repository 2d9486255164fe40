#include "tangent/constraints/constraint_set.hpp"

#include <gtest/gtest.h>

#include <gmock/gmock.h>

#include <Eigen/Geometry>
#include <random>

namespace tangent::constraints {
namespace {

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n;
  Eigen::Quaterniond q(n(rng), n(rng), n(rng), n(rng));
  return q.normalized().toRotationMatrix();
}

Eigen::Vector3d randomVector(std::mt19937& rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return {u(rng), u(rng), u(rng)};
}

ConstraintSet randomSet(std::mt19937& rng) {
  std::uniform_int_distribution<int> count(0, 5);
  std::uniform_real_distribution<double> u(-3, 3);
  ConstraintSet s;
  s.frame = "base";
  s.created = "2026-12-12T22:00:00Z";
  s.source_scene = "scenes/a b/c:\"quoted\"";
  s.source_tool = "tangent 0.1.0";
  s.margin_m = std::abs(u(rng)) * 1e-2;
  if (rng() % 2) {
    Workspace w;
    w.min_m = randomVector(rng, -2, -0.1);
    w.max_m = randomVector(rng, 0.1, 2);
    s.workspace = w;
  }
  const int planes = count(rng), boxes = count(rng);
  for (int i = 0; i < planes; ++i)
    s.planes.push_back({"plane_" + std::to_string(i), randomVector(rng, -1, 1).normalized(), u(rng)});
  for (int i = 0; i < boxes; ++i) {
    Box b;
    // names YAML would retype (a bool, a number) must come back as strings
    b.name = i % 2 ? "obj_" + std::to_string(i) : (i == 0 ? std::string("true") : std::to_string(i));
    b.id = i % 3 == 0 ? -1 : i;
    b.center_m = randomVector(rng, -1, 1);
    b.R_base_box = randomRotation(rng);
    b.size_m = randomVector(rng, 1e-4, 0.5);
    b.velocity_mps = randomVector(rng, -1, 1);
    b.angular_velocity_radps = randomVector(rng, -1, 1);
    b.points = static_cast<long long>(rng() % 100000);
    b.views = static_cast<long long>(rng() % 4);
    if (rng() % 3) {  // boxes without a source must still round-trip
      std::uniform_real_distribution<double> share(0, 1);
      BoxSource src;
      src.method = static_cast<BoxSourceMethod>(rng() % 3);
      // camera names YAML would retype or that need quotes must come back as the same strings
      const char* names[] = {"left", "right", "top", "cam 4", "yes", "1"};
      const std::size_t n = 1 + rng() % 3, first = rng() % 6;
      for (std::size_t k = 0; k < n; ++k) src.views.push_back(names[(first + k) % 6]);
      src.valid_depth_share = rng() % 5 ? share(rng) : 1.0;
      src.consistent_depth_share = rng() % 5 ? src.valid_depth_share * share(rng) : 0.0;
      src.conservative = src.method == BoxSourceMethod::kHull && n == 1;
      b.source = src;
    }
    s.boxes.push_back(b);
  }
  return s;
}

void expectEqual(const ConstraintSet& a, const ConstraintSet& b) {
  EXPECT_EQ(a.frame, b.frame);
  EXPECT_EQ(a.created, b.created);
  EXPECT_EQ(a.source_scene, b.source_scene);
  EXPECT_EQ(a.source_tool, b.source_tool);
  EXPECT_EQ(a.margin_m, b.margin_m);
  ASSERT_EQ(a.workspace.has_value(), b.workspace.has_value());
  if (a.workspace) {
    EXPECT_EQ(a.workspace->min_m, b.workspace->min_m);
    EXPECT_EQ(a.workspace->max_m, b.workspace->max_m);
  }
  ASSERT_EQ(a.planes.size(), b.planes.size());
  for (std::size_t i = 0; i < a.planes.size(); ++i) {
    EXPECT_EQ(a.planes[i].name, b.planes[i].name);
    EXPECT_EQ(a.planes[i].normal, b.planes[i].normal);  // exact: shortest round-trip digits
    EXPECT_EQ(a.planes[i].offset_m, b.planes[i].offset_m);
  }
  ASSERT_EQ(a.boxes.size(), b.boxes.size());
  for (std::size_t i = 0; i < a.boxes.size(); ++i) {
    const Box &x = a.boxes[i], &y = b.boxes[i];
    EXPECT_EQ(x.name, y.name);
    EXPECT_EQ(x.id, y.id);
    EXPECT_EQ(x.center_m, y.center_m);
    EXPECT_EQ(x.R_base_box, y.R_base_box);
    EXPECT_EQ(x.size_m, y.size_m);
    EXPECT_EQ(x.velocity_mps, y.velocity_mps);
    EXPECT_EQ(x.angular_velocity_radps, y.angular_velocity_radps);
    EXPECT_EQ(x.points, y.points);
    EXPECT_EQ(x.views, y.views);
    ASSERT_EQ(x.source.has_value(), y.source.has_value()) << x.name;
    if (x.source) {
      EXPECT_EQ(x.source->method, y.source->method);
      EXPECT_EQ(x.source->views, y.source->views);
      EXPECT_EQ(x.source->valid_depth_share, y.source->valid_depth_share);  // exact
      EXPECT_EQ(x.source->consistent_depth_share, y.source->consistent_depth_share);
      EXPECT_EQ(x.source->conservative, y.source->conservative);
    }
  }
}

TEST(ConstraintSet, RandomRoundTripIsExact) {
  std::mt19937 rng(20261212);
  for (int trial = 0; trial < 200; ++trial) {
    const ConstraintSet s = randomSet(rng);
    const std::string text = writeConstraintSet(s);
    const auto back = parseConstraintSet(text, "roundtrip.yaml");
    ASSERT_TRUE(back.ok()) << back.message() << "\n" << text;
    expectEqual(s, *back);
    // stable: writing what was read gives the same bytes
    EXPECT_EQ(writeConstraintSet(*back), text);
  }
}

TEST(ConstraintSet, ReadsTheFormatsExample) {
  const auto r = readConstraintSet(std::string(TANGENT_SOURCE_DIR) + "/data/samples/constraints.yaml");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_EQ(r->frame, "base");
  EXPECT_DOUBLE_EQ(r->margin_m, 0.02);
  ASSERT_TRUE(r->workspace);
  EXPECT_EQ(r->workspace->max_m, Eigen::Vector3d(0.9, 0.6, 1.2));
  ASSERT_EQ(r->planes.size(), 1u);
  EXPECT_EQ(r->planes[0].normal, Eigen::Vector3d::UnitZ());
  ASSERT_EQ(r->boxes.size(), 2u);
  EXPECT_EQ(r->boxes[0].name, "mug");
  EXPECT_EQ(r->boxes[0].id, 2);
  EXPECT_EQ(r->boxes[0].points, 1834);
  EXPECT_NEAR(r->boxes[0].R_base_box(1, 0), 0.5, 1e-15);
  EXPECT_EQ(r->boxes[1].views, 2);
  EXPECT_EQ(r->boxes[1].velocity_mps, Eigen::Vector3d::Zero());  // optional, defaults to 0
  // a source in flow style and one in block style, as the writer writes it
  ASSERT_TRUE(r->boxes[0].source);
  EXPECT_EQ(r->boxes[0].source->method, BoxSourceMethod::kPoints);
  EXPECT_EQ(r->boxes[0].source->views, (std::vector<std::string>{"left", "right", "top"}));
  EXPECT_FALSE(r->boxes[0].source->conservative);  // optional, defaults to false
  ASSERT_TRUE(r->boxes[1].source);
  EXPECT_EQ(r->boxes[1].source->method, BoxSourceMethod::kPointsAndSilhouette);
  EXPECT_EQ(r->boxes[1].source->valid_depth_share, 0.88);
  EXPECT_EQ(r->boxes[1].source->consistent_depth_share, 0.71);
}

TEST(ConstraintSet, OptionalSectionsMayBeAbsent) {
  const auto r = parseConstraintSet("format: tangent/constraints\nversion: 1\nframe: base\n", "m.yaml");
  ASSERT_TRUE(r.ok()) << r.message();
  EXPECT_FALSE(r->workspace);
  EXPECT_TRUE(r->boxes.empty());
  EXPECT_EQ(r->margin_m, 0.0);
}

TEST(ConstraintSet, WriterKeepsTheKeyOrder) {
  std::mt19937 rng(7);
  ConstraintSet s = randomSet(rng);
  s.workspace = Workspace{Eigen::Vector3d(-1, -1, 0), Eigen::Vector3d(1, 1, 1)};
  const std::string text = writeConstraintSet(s);
  const char* order[] = {"format:", "version:", "frame:", "created:", "source:", "margin:",
                         "workspace:", "planes:", "boxes:"};
  std::size_t last = 0;
  for (const char* key : order) {
    const std::size_t at = text.find(key);
    ASSERT_NE(at, std::string::npos) << key;
    EXPECT_GE(at, last) << key;
    last = at;
  }
}

TEST(ConstraintSet, RandomSetsHaveBoxesWithAndWithoutSource) {
  // guards the round-trip test above: both kinds of box are exercised
  std::mt19937 rng(20261212);
  int with = 0, without = 0;
  for (int trial = 0; trial < 200; ++trial)
    for (const Box& b : randomSet(rng).boxes) ++(b.source ? with : without);
  EXPECT_GT(with, 50);
  EXPECT_GT(without, 50);
}

TEST(ConstraintSet, BoxSourceMethodNames) {
  for (BoxSourceMethod m :
       {BoxSourceMethod::kPoints, BoxSourceMethod::kPointsAndSilhouette, BoxSourceMethod::kHull})
    EXPECT_EQ(parseBoxSourceMethod(toString(m)), m);
  EXPECT_STREQ(toString(BoxSourceMethod::kPointsAndSilhouette), "points+silhouette");
  EXPECT_FALSE(parseBoxSourceMethod("Hull"));
  EXPECT_FALSE(parseBoxSourceMethod(""));
}

// one box with every key, as perception writes it
ConstraintSet jarSet() {
  ConstraintSet s;
  s.created = "2026-12-12T22:00:00Z";
  Box b;
  b.name = "glass_jar";
  b.id = 7;
  b.center_m = {0.5, -0.1, 0.06};
  b.size_m = {0.08, 0.08, 0.12};
  b.views = 4;
  b.source = BoxSource{BoxSourceMethod::kHull, {"left", "right", "front", "back"}, 0.83, 0.04, false};
  s.boxes.push_back(b);
  return s;
}

TEST(ConstraintSet, WritesTheSourceAsABlockInTheBox) {
  const std::string text = writeConstraintSet(jarSet());
  EXPECT_EQ(text,
            "format: tangent/constraints\n"
            "version: 1\n"
            "frame: base\n"
            "created: \"2026-12-12T22:00:00Z\"\n"
            "margin: 0\n"
            "planes: []\n"
            "boxes:\n"
            "  - name: glass_jar\n"
            "    id: 7\n"
            "    center: [0.5, -0.1, 0.06]\n"
            "    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n"
            "    size: [0.08, 0.08, 0.12]\n"
            "    velocity: [0, 0, 0]\n"
            "    angular_velocity: [0, 0, 0]\n"
            "    points: 0\n"
            "    views: 4\n"
            "    source:\n"
            "      method: hull\n"
            "      views: [left, right, front, back]\n"
            "      valid_depth_share: 0.83\n"
            "      consistent_depth_share: 0.04\n"
            "      conservative: false\n");
  const auto back = parseConstraintSet(text, "jar.yaml");
  ASSERT_TRUE(back.ok()) << back.message();
  expectEqual(jarSet(), *back);

  // the other two methods are plain scalars too; a one-view hull says so
  ConstraintSet s = jarSet();
  s.boxes[0].source->method = BoxSourceMethod::kPointsAndSilhouette;
  EXPECT_THAT(writeConstraintSet(s), ::testing::HasSubstr("\n      method: points+silhouette\n"));
  s.boxes[0].source = BoxSource{BoxSourceMethod::kHull, {"top"}, 0, 0, true};
  const std::string one_view = writeConstraintSet(s);
  EXPECT_THAT(one_view, ::testing::HasSubstr("      views: [top]\n      valid_depth_share: 0\n"
                                             "      consistent_depth_share: 0\n"
                                             "      conservative: true\n"));
  const auto again = parseConstraintSet(one_view, "one_view.yaml");
  ASSERT_TRUE(again.ok()) << again.message();
  EXPECT_TRUE(again->boxes[0].source->conservative);
}

const char* const kOldBoxes =
    "format: tangent/constraints\nversion: 1\nframe: base\n"
    "boxes:\n"
    "  - name: a\n"
    "    center: [0, 0, 0]\n"
    "    rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]]\n"
    "    size: [1, 1, 1]\n"
    "    points: 12\n"
    "    views: 2\n";

TEST(ConstraintSet, BoxesWithoutSourceStillRead) {
  // files written before `source` existed (same version 1): the box has no source, and none is
  // written back
  const auto r = parseConstraintSet(kOldBoxes, "old.yaml");
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_EQ(r->boxes.size(), 1u);
  EXPECT_FALSE(r->boxes[0].source);
  EXPECT_EQ(r->boxes[0].views, 2);
  EXPECT_EQ(writeConstraintSet(*r).find("source"), std::string::npos);
  // an explicit null is the same as no source
  const auto null_source = parseConstraintSet(std::string(kOldBoxes) + "    source: ~\n", "n.yaml");
  ASSERT_TRUE(null_source.ok()) << null_source.message();
  EXPECT_FALSE(null_source->boxes[0].source);
}

TEST(ConstraintSet, ReadsAFlowSourceAndIgnoresUnknownKeys) {
  // unknown keys are ignored here as in the rest of the reader (constraints/README.md#common-rules)
  const auto r = parseConstraintSet(
      std::string(kOldBoxes) +
          "    source: {method: points+silhouette, views: [left, \"cam 2\"], valid_depth_share: 1,"
          " consistent_depth_share: 0.25, conservative: no, erosion_px: 3}\n",
      "flow.yaml");
  ASSERT_TRUE(r.ok()) << r.message();
  ASSERT_TRUE(r->boxes[0].source);
  const BoxSource& s = *r->boxes[0].source;
  EXPECT_EQ(s.method, BoxSourceMethod::kPointsAndSilhouette);
  EXPECT_EQ(s.views, (std::vector<std::string>{"left", "cam 2"}));
  EXPECT_EQ(s.valid_depth_share, 1.0);
  EXPECT_EQ(s.consistent_depth_share, 0.25);
  EXPECT_FALSE(s.conservative);
  // `conservative` is optional, default false
  const auto no_flag = parseConstraintSet(
      std::string(kOldBoxes) +
          "    source: {method: points, views: [left], valid_depth_share: 0.9, consistent_depth_share: 0.9}\n",
      "flag.yaml");
  ASSERT_TRUE(no_flag.ok()) << no_flag.message();
  EXPECT_FALSE(no_flag->boxes[0].source->conservative);
}

struct SourceCase {
  const char* source;  // the value of `source:` on line 11 of kOldBoxes + that line
  const char* key;
  const char* at;      // where the error points: column of this text in `source`
  const char* reason;  // substring of the message
};

const SourceCase kSourceErrors[] = {
    {"{method: convex, views: [left], valid_depth_share: 0.5, consistent_depth_share: 0.5}",
     "boxes[0].source.method", "convex",
     "unknown method 'convex' (expected one of: points, points+silhouette, hull)"},
    {"{views: [left], valid_depth_share: 0.5, consistent_depth_share: 0.5}",
     "boxes[0].source.method", "{", "missing required key"},
    {"{method: hull, valid_depth_share: 0.5, consistent_depth_share: 0.5}",
     "boxes[0].source.views", "{", "missing required key"},
    {"{method: hull, views: [], valid_depth_share: 0.5, consistent_depth_share: 0.5}",
     "boxes[0].source.views", "[]", "expected at least 1 camera name, got an empty list"},
    {"{method: hull, views: left, valid_depth_share: 0.5, consistent_depth_share: 0.5}",
     "boxes[0].source.views", "left", "expected a list, got 'left'"},
    {"{method: hull, views: [left, \"\"], valid_depth_share: 0.5, consistent_depth_share: 0.5}",
     "boxes[0].source.views[1]", "\"\"", "must not be empty"},
    {"{method: hull, views: [left, top, left], valid_depth_share: 0.5, consistent_depth_share: 0.5}",
     "boxes[0].source.views[2]", "left]", "duplicate view 'left'"},
    {"{method: hull, views: [left], valid_depth_share: 1.5, consistent_depth_share: 0.5}",
     "boxes[0].source.valid_depth_share", "1.5", "must be in [0, 1], got 1.5"},
    {"{method: hull, views: [left], valid_depth_share: 0.5, consistent_depth_share: -0.25}",
     "boxes[0].source.consistent_depth_share", "-0.25", "must be in [0, 1], got -0.25"},
    {"{method: hull, views: [left], valid_depth_share: 0.4, consistent_depth_share: 0.6}",
     "boxes[0].source.consistent_depth_share", "0.6", "must be <= valid_depth_share (0.4), got 0.6"},
    {"{method: hull, views: [left], valid_depth_share: .nan, consistent_depth_share: 0}",
     "boxes[0].source.valid_depth_share", ".nan", "must be a finite number, got '.nan'"},
    {"{method: hull, views: [left], valid_depth_share: .inf, consistent_depth_share: 0}",
     "boxes[0].source.valid_depth_share", ".inf", "must be a finite number, got '.inf'"},
    {"{method: hull, views: [left], valid_depth_share: most, consistent_depth_share: 0}",
     "boxes[0].source.valid_depth_share", "most", "expected a number, got 'most'"},
    {"{method: hull, views: [left], valid_depth_share: 0.5}",
     "boxes[0].source.consistent_depth_share", "{", "missing required key"},
    {"{method: hull, views: [left], valid_depth_share: 0, consistent_depth_share: 0, conservative: maybe}",
     "boxes[0].source.conservative", "maybe", "expected true or false, got 'maybe'"},
    {"{method: points, views: [left], valid_depth_share: 0, consistent_depth_share: 0, conservative: true}",
     "boxes[0].source.conservative", "true", "true only with method hull"},
    {"{method: hull, method: points, views: [left], valid_depth_share: 0, consistent_depth_share: 0}",
     "boxes[0].source.method", "method: points", "duplicate key"},
    {"hull", "boxes[0].source", "hull", "expected a map, got 'hull'"},
};

TEST(ConstraintSet, SourceErrorsNameTheLineAndKey) {
  const int line = 11;                          // the `source:` line appended to kOldBoxes
  const std::string prefix = "    source: ";    // the value starts in column 13
  for (const SourceCase& c : kSourceErrors) {
    const std::string text = std::string(kOldBoxes) + prefix + c.source + "\n";
    const auto r = parseConstraintSet(text, "cs.yaml");
    ASSERT_FALSE(r.ok()) << c.source << " was accepted";
    const Diagnostic& d = r.errors().front();
    const int column = static_cast<int>(prefix.size() + std::string(c.source).find(c.at)) + 1;
    EXPECT_EQ(d.file, "cs.yaml") << d.str();
    EXPECT_EQ(d.line, line) << d.str();
    EXPECT_EQ(d.column, column) << d.str();
    EXPECT_EQ(d.key, c.key) << d.str();
    EXPECT_THAT(d.message, ::testing::HasSubstr(c.reason)) << d.str();
    EXPECT_EQ(r.errors().size(), 1u) << r.message();
    EXPECT_EQ(d.str().find('\n'), std::string::npos);
  }
  // the one-line rendering the CLI prints
  const auto r = parseConstraintSet(std::string(kOldBoxes) + prefix + kSourceErrors[0].source + "\n",
                                    "cs.yaml");
  EXPECT_EQ(r.errors().front().str(),
            "cs.yaml:11:22: boxes[0].source.method: unknown method 'convex' (expected one of: "
            "points, points+silhouette, hull)");
}

TEST(ConstraintSet, SourceReportsEveryProblem) {
  const auto r = parseConstraintSet(
      std::string(kOldBoxes) +
          "    source:\n"
          "      method: convex\n"
          "      views: [left, left]\n"
          "      valid_depth_share: 2\n"
          "      consistent_depth_share: 0.5\n",
      "cs.yaml");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.errors().size(), 3u) << r.message();
  EXPECT_EQ(r.errors()[0].key, "boxes[0].source.method");
  EXPECT_EQ(r.errors()[0].line, 12);
  EXPECT_EQ(r.errors()[1].key, "boxes[0].source.views[1]");
  EXPECT_EQ(r.errors()[1].line, 13);
  EXPECT_EQ(r.errors()[2].key, "boxes[0].source.valid_depth_share");
  EXPECT_EQ(r.errors()[2].line, 14);
}

TEST(ConstraintSet, SaveIsAtomicAndReadable) {
  const std::string path = ::testing::TempDir() + "/tangent_cs_save.yaml";
  std::mt19937 rng(3);
  const ConstraintSet s = randomSet(rng);
  ASSERT_TRUE(saveConstraintSet(s, path).empty());
  const auto back = readConstraintSet(path);
  ASSERT_TRUE(back.ok()) << back.message();
  expectEqual(s, *back);
  const auto fail = saveConstraintSet(s, "/no/such/dir/c.yaml");
  ASSERT_EQ(fail.size(), 1u);
  EXPECT_EQ(fail[0].file, "/no/such/dir/c.yaml");
}

}  // namespace
}  // namespace tangent::constraints
