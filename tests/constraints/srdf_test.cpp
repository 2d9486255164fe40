// Self-collision pairs from the real FR3 SRDF, the SRDF reader's errors (file and line), and the
// filter config's self_collision.srdf key.
#include "tangent/constraints/srdf.hpp"

#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "../common/paths.hpp"
#include "../common/scenarios.hpp"

namespace tangent::constraints {
namespace {

using namespace tangent::testing;
using ::testing::HasSubstr;

const std::string kFr3Srdf = shared("robots/fr3/resources/fr3/fr3.srdf");

TEST(Srdf, ReadsEveryDisabledPairOfTheFr3) {
  const auto srdf = readSrdf(kFr3Srdf);
  ASSERT_TRUE(srdf.ok()) << srdf.message();
  EXPECT_EQ(srdf->robot, "fr3");
  // the file holds 41 <disable_collisions> elements (grep -c disable_collisions)
  ASSERT_EQ(srdf->disabled.size(), 41u);
  const auto& first = srdf->disabled.front();
  EXPECT_EQ(first.link1, "fr3_link0");
  EXPECT_EQ(first.link2, "fr3_link1");
  EXPECT_EQ(first.reason, "Adjacent");
  // its line, found independently by scanning the text
  std::ifstream in(kFr3Srdf);
  std::string line;
  int lineno = 0, first_line = 0;
  while (std::getline(in, line) && !first_line) {
    ++lineno;
    if (line.find("<disable_collisions") != std::string::npos) first_line = lineno;
  }
  EXPECT_EQ(first.line, first_line);
  EXPECT_EQ(srdf->disabled.back().link2, "fr3_rightfinger");
}

TEST(Srdf, Fr3PairsAreTheNonAdjacentLinksTheSrdfDoesNotDisable) {
  Robot robot = loadBundled("fr3");
  const auto srdf = readSrdf(kFr3Srdf);
  ASSERT_TRUE(srdf.ok());
  const auto pairs = selfCollisionPairs(robot.model, robot.cover, *srdf);
  ASSERT_TRUE(pairs.ok()) << pairs.message();
  // by hand from fr3.srdf: links at "chain level" 0 (link0) … 7 (link7, hand, fingers), adjacent
  // when the levels differ by at most one; of the rest the SRDF disables everything of link3 and
  // link4, and link0-link2/3/4, link1-link3/4, link2-link4/6, link5-link7
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"fr3_link0", "fr3_link5"}, {"fr3_link0", "fr3_link6"}, {"fr3_link0", "fr3_link7"},
      {"fr3_link0", "fr3_hand"}, {"fr3_link0", "fr3_leftfinger"}, {"fr3_link0", "fr3_rightfinger"},
      {"fr3_link1", "fr3_link5"}, {"fr3_link1", "fr3_link6"}, {"fr3_link1", "fr3_link7"},
      {"fr3_link1", "fr3_hand"}, {"fr3_link1", "fr3_leftfinger"}, {"fr3_link1", "fr3_rightfinger"},
      {"fr3_link2", "fr3_link5"}, {"fr3_link2", "fr3_link7"}, {"fr3_link2", "fr3_hand"},
      {"fr3_link2", "fr3_leftfinger"}, {"fr3_link2", "fr3_rightfinger"},
      {"fr3_link5", "fr3_hand"}, {"fr3_link5", "fr3_leftfinger"}, {"fr3_link5", "fr3_rightfinger"}};
  auto sorted = [](std::vector<std::pair<std::string, std::string>> v) {
    std::sort(v.begin(), v.end());
    return v;
  };
  EXPECT_EQ(sorted(*pairs), sorted(expected));
  // none of them is disabled in the file, whatever the order of link1/link2
  for (const auto& [a, b] : *pairs)
    for (const auto& d : srdf->disabled)
      EXPECT_FALSE((d.link1 == a && d.link2 == b) || (d.link1 == b && d.link2 == a)) << a << " / " << b;
  // rows: one per sphere pair; the self-collision Jacobians are checked in rows_test
  RowSetOptions o;
  o.self_collision_pairs = *pairs;
  const auto rows = RowSet::build(robot.model, robot.cover, ConstraintSet{}, o);
  ASSERT_TRUE(rows.ok()) << rows.message();
  std::size_t expected_rows = 0;
  for (const auto& [a, b] : *pairs) expected_rows += robot.cover.find(a)->spheres.size() * robot.cover.find(b)->spheres.size();
  std::size_t self_rows = 0;
  for (const auto& info : rows->info()) self_rows += info.type == RowType::kSelfCollision;
  EXPECT_EQ(self_rows, expected_rows);
  // at the FR3's "ready" pose (SRDF group_state) no pair is in collision
  Eigen::VectorXd q(7), k(rows->rows()), psi(rows->rows());
  q << 0, -0.7853981633974483, 0, -2.356194490192345, 0, 1.5707963267948966, 0.7853981633974483;
  Eigen::MatrixXd J(rows->rows(), 7);
  RowSet set = *rows;
  set.evaluate(q, k, J, psi);
  for (int i = 0; i < set.rows(); ++i)
    if (set.type(i) == RowType::kSelfCollision) {
      EXPECT_LT(k[i], 0) << set.describe(i);
    }
}

TEST(Srdf, ErrorsNameFileAndLine) {
  auto bad = parseSrdf("<robot name=\"r\">\n  <disable_collisions link1=\"a\"/>\n</robot>\n", "x.srdf");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.errors().front().str(), HasSubstr("x.srdf:2:1: disable_collisions: needs the attributes link1 and link2"));
  bad = parseSrdf("<robot>\n<disable_collisions link1=\"a\" link2=\"b\">\n</robot>\n", "y.srdf");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.errors().front().str(), HasSubstr("y.srdf:"));
  EXPECT_THAT(bad.errors().front().str(), HasSubstr("bad XML"));
  bad = parseSrdf("<robt/>", "z.srdf");
  ASSERT_FALSE(bad.ok());
  EXPECT_THAT(bad.errors().front().str(), HasSubstr("z.srdf:1:1: not an SRDF"));
  EXPECT_FALSE(readSrdf("/no/such.srdf").ok());
  // a link the model does not have
  Robot robot = loadBundled("fr3");
  const auto typo = parseSrdf("<robot name=\"fr3\">\n\n  <disable_collisions link1=\"fr3_link1\" link2=\"fr3_lnk5\" reason=\"Never\"/>\n</robot>",
                              "typo.srdf");
  ASSERT_TRUE(typo.ok());
  const auto pairs = selfCollisionPairs(robot.model, robot.cover, *typo);
  ASSERT_FALSE(pairs.ok());
  EXPECT_THAT(pairs.errors().front().str(), HasSubstr("typo.srdf:3:1: disable_collisions: link 'fr3_lnk5' is not in the robot"));
}

TEST(Srdf, FilterConfigSrdfKeyAddsToTheExplicitPairs) {
  Robot robot = loadBundled("fr3");
  const std::string dir = ::testing::TempDir();
  writeTemp("srdf_test.srdf", "<robot name=\"fr3\">\n"
                              "  <disable_collisions link1=\"fr3_link0\" link2=\"fr3_link5\" reason=\"Never\"/>\n"
                              "</robot>\n");
  const std::string text = "format: tangent/filter\nversion: 1\nrate_hz: 60\nslack: exp\nbeta: 10\ntau: 1.0e-3\n"
                           "self_collision:\n  margin: 0.01\n  srdf: srdf_test.srdf\n  pairs: [[fr3_link5, fr3_link1], [fr3_link3, fr3_hand]]\n";
  const auto file = parseFilterFile(text, dir + "/filter.yaml");
  ASSERT_TRUE(file.ok()) << file.message();
  EXPECT_EQ(file->self_collision_srdf, (std::filesystem::path(dir) / "srdf_test.srdf").lexically_normal().string());
  const auto options = rowOptions(*file, robot.model, robot.cover);
  ASSERT_TRUE(options.ok()) << options.message();
  const auto& pairs = options->self_collision_pairs;
  // the explicit ones first (kept even where adjacency rules would not derive them), then the
  // derived, each unordered pair once
  ASSERT_GE(pairs.size(), 2u);
  EXPECT_EQ(pairs[0], std::make_pair(std::string("fr3_link5"), std::string("fr3_link1")));
  EXPECT_EQ(pairs[1], std::make_pair(std::string("fr3_link3"), std::string("fr3_hand")));
  std::set<std::pair<std::string, std::string>> unique;
  for (const auto& [a, b] : pairs) EXPECT_TRUE(unique.emplace(std::min(a, b), std::max(a, b)).second) << a << " " << b;
  EXPECT_EQ(unique.count({"fr3_link0", "fr3_link5"}), 0u) << "disabled in the SRDF";
  EXPECT_EQ(unique.count({"fr3_link0", "fr3_link6"}), 1u) << "derived";
  EXPECT_EQ(unique.count({"fr3_link5", "fr3_link6"}), 0u) << "adjacent";
  // without an SRDF the pairs key stays required; a missing SRDF is reported at resolve time
  EXPECT_FALSE(parseFilterFile("format: tangent/filter\nversion: 1\nrate_hz: 60\nslack: exp\nbeta: 10\ntau: 1.0e-3\n"
                               "self_collision: {margin: 0.01}\n", "f.yaml").ok());
  const auto missing = parseFilterFile("format: tangent/filter\nversion: 1\nrate_hz: 60\nslack: exp\nbeta: 10\ntau: 1.0e-3\n"
                                       "self_collision: {srdf: /no/such.srdf}\n", "f.yaml");
  ASSERT_TRUE(missing.ok()) << missing.message();
  const auto unresolved = rowOptions(*missing, robot.model, robot.cover);
  ASSERT_FALSE(unresolved.ok());
  EXPECT_THAT(unresolved.errors().front().str(), HasSubstr("/no/such.srdf"));
}

}  // namespace
}  // namespace tangent::constraints
