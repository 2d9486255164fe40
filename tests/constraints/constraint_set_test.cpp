#include "tangent/constraints/constraint_set.hpp"

#include <gtest/gtest.h>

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
