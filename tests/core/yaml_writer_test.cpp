#include "tangent/core/yaml_writer.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <random>

#include "tangent/core/yaml_reader.hpp"

namespace tangent::detail {
namespace {

TEST(YamlWriter, NumbersRoundTripExactlyAndShortly) {
  EXPECT_EQ(yamlNumber(0.1), "0.1");
  EXPECT_EQ(yamlNumber(-0.0), "0");
  EXPECT_EQ(yamlNumber(1e-300), "1e-300");
  std::mt19937_64 rng(42);
  Diagnostics errors;
  YamlReader r("n.yaml", &errors);
  for (int i = 0; i < 20000; ++i) {
    double v;
    const std::uint64_t bits = rng();
    std::memcpy(&v, &bits, sizeof v);
    if (!std::isfinite(v)) continue;
    const std::string text = "v: " + yamlNumber(v) + "\n";
    auto root = r.parse(text);
    ASSERT_TRUE(root);
    const auto back = r.number(r.required(*root, "v"));
    ASSERT_TRUE(back) << text;
    ASSERT_EQ(*back, v) << text;
  }
  EXPECT_TRUE(errors.empty());
}

TEST(YamlWriter, StringsThatYamlWouldRetypeAreQuoted) {
  for (const std::string s : {"true", "no", "null", "~", "1.5", ".inf", "a: b", "- x", "#c", "",
                              "with \"quotes\"", "tab\there", "new\nline", "[list]", "{map}",
                              "  padded", "é unicode"}) {
    const YAML::Node n = YAML::Load("k: " + yamlString(s));
    ASSERT_TRUE(n["k"].IsScalar()) << s;
    EXPECT_EQ(n["k"].Scalar(), s) << yamlString(s);
  }
  EXPECT_EQ(yamlString("fr3_link1"), "fr3_link1");
  EXPECT_EQ(yamlString("data/scenes/x"), "data/scenes/x");
}

TEST(YamlWriter, BlocksAndItemsIndent) {
  YamlOut out;
  out.field("a", "1").open("list");
  out.item().field("x", "1").field("y", "2").close();
  out.item().field("x", "3").open("inner").element("[1, 2]").close().close();
  out.close().field("b", "2");
  EXPECT_EQ(out.str(),
            "a: 1\nlist:\n  - x: 1\n    y: 2\n  - x: 3\n    inner:\n      - [1, 2]\nb: 2\n");
  const YAML::Node n = YAML::Load(out.str());
  EXPECT_EQ(n["list"][1]["inner"][0][1].as<int>(), 2);
}

}  // namespace
}  // namespace tangent::detail
