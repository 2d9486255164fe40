// The filter config (filter_config.cpp): the YAML reader (the shipped presets key by key, every
// optional key and its default, each error with file:line:column and key), makeConfig() (G and
// the brake limits from the URDF, λ_c, the rate), and validate(), the rules AtacomFilter::create()
// enforces, every one of them naming its field.
#include "tangent/constraints/filter_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>

#include "../common/paths.hpp"
#include "../common/scenarios.hpp"

namespace tangent::constraints {
namespace {

using namespace tangent::testing;
using ::testing::HasSubstr;

const std::string kFilters = std::string(TANGENT_SOURCE_DIR) + "/data/filters/";
// the required keys; every case below appends to it, so its line 7 is the first added line
const std::string kRequired = "format: tangent/filter\nversion: 1\nrate_hz: 60\nslack: exp\nbeta: 10\ntau: 1.0e-3\n";

TEST(FilterConfigFile, ReadsThePickPresetKeyByKey) {
  const auto f = readFilterFile(kFilters + "pick_fr3.yaml");
  ASSERT_TRUE(f.ok()) << f.message();
  EXPECT_EQ(f->rate_hz, 60);
  EXPECT_EQ(f->filter.atacom.slack, SlackFunction::kExp);
  for (double b : {f->filter.beta_joint, f->filter.beta_scene, f->filter.beta_self, f->filter.beta_point}) EXPECT_EQ(b, 10);
  EXPECT_EQ(f->filter.atacom.tau, 1e-3);
  EXPECT_EQ(f->filter.atacom.slack_velocity, 30);
  EXPECT_FALSE(f->lambda_c_given);
  EXPECT_TRUE(f->filter.atacom.drift_clipping);
  EXPECT_EQ(f->filter.guard_gamma, 0.5);
  EXPECT_EQ(f->filter.guard_curvature, 2.0);
  EXPECT_EQ(f->filter.stale_after_s, 0.1);
  EXPECT_EQ(f->velocity_scale, 1.0);
  EXPECT_EQ(f->deceleration_radps2, 10);
  EXPECT_EQ(f->rows.joint_margin_rad, 0.05);
  EXPECT_EQ(f->rows.self_collision_margin_m, 0.01);
  ASSERT_EQ(f->rows.self_collision_pairs.size(), 9u);
  EXPECT_EQ(f->rows.self_collision_pairs[0], std::make_pair(std::string("fr3_link1"), std::string("fr3_link5")));
  EXPECT_EQ(f->rows.self_collision_pairs[8], std::make_pair(std::string("fr3_link3"), std::string("fr3_hand")));
  EXPECT_TRUE(f->self_collision_srdf.empty());
  EXPECT_TRUE(f->rows.link_points.empty());
  // the fingers are scene links, 5 mm off the table (#13)
  EXPECT_THAT(f->rows.scene_links, ::testing::Contains(std::string("fr3_leftfinger")));
  EXPECT_THAT(f->rows.scene_links, ::testing::Contains(std::string("fr3_rightfinger")));
  ASSERT_EQ(f->rows.plane_margins.size(), 2u);
  EXPECT_EQ(f->rows.plane_margins[0], std::make_pair(std::string("fr3_leftfinger"), 0.005));
  EXPECT_EQ(f->rows.plane_margins[1], std::make_pair(std::string("fr3_rightfinger"), 0.005));
  EXPECT_EQ(f->filter.v_max.size(), 0) << "filled by makeConfig()";
  EXPECT_EQ(f->filter.a_max.size(), 0);
  // the comparison preset without them
  const auto hand = readFilterFile(kFilters + "pick_fr3_hand_only.yaml");
  ASSERT_TRUE(hand.ok()) << hand.message();
  EXPECT_TRUE(hand->rows.scene_links.empty());
  EXPECT_TRUE(hand->rows.plane_margins.empty());
}

TEST(FilterConfigFile, PlaneMarginsNameTheirLineAndKey) {
  const auto f = parseFilterFile(kRequired + "plane_margins:\n  - {link: fr3_leftfinger, margin: -0.01}\n  - {margin: 0}\n",
                                 "f.yaml");
  ASSERT_FALSE(f.ok());
  EXPECT_THAT(f.message(), HasSubstr("f.yaml:8:"));
  EXPECT_THAT(f.message(), HasSubstr("plane_margins[0].margin: must be >= 0, got -0.01"));
  EXPECT_THAT(f.message(), HasSubstr("plane_margins[1].link: missing required key"));
}

TEST(FilterConfigFile, ReadsTheAirHockeyPresetKeyByKey) {
  const auto f = readFilterFile(kFilters + "air_hockey_iiwa14.yaml");
  ASSERT_TRUE(f.ok()) << f.message();
  EXPECT_EQ(f->rate_hz, 50);
  EXPECT_EQ(f->filter.beta_point, 2);
  EXPECT_EQ(f->filter.beta_joint, 2);
  EXPECT_EQ(f->filter.atacom.tau, 1e-6);
  EXPECT_EQ(f->filter.atacom.slack_velocity, 1000);
  EXPECT_EQ(f->rows.scene_links, std::vector<std::string>{"iiwa_link_7"});
  EXPECT_TRUE(f->rows.self_collision_pairs.empty());
  ASSERT_EQ(f->rows.link_points.size(), 7u);
  const LinkPointRow& z_high = f->rows.link_points[1];
  EXPECT_EQ(z_high.name, "ee z_high");
  EXPECT_EQ(z_high.link, "iiwa_link_ee");
  EXPECT_EQ(z_high.axis, 2);
  EXPECT_EQ(z_high.bound_m, 0.35);
  EXPECT_TRUE(z_high.upper);
  const LinkPointRow& x_low = f->rows.link_points[2];
  EXPECT_EQ(x_low.axis, 0);
  EXPECT_EQ(x_low.bound_m, 0.35);
  EXPECT_FALSE(x_low.upper);
  EXPECT_EQ(f->rows.link_points[6].name, "elbow z_low");
  EXPECT_EQ(f->rows.link_points[6].link, "iiwa_link_4");
}

TEST(FilterConfigFile, OptionalKeysAndTheirDefaults) {
  // only the required keys: everything else at its documented default
  const auto minimal = parseFilterFile(kRequired, "minimal.yaml");
  ASSERT_TRUE(minimal.ok()) << minimal.message();
  const FilterFile defaults;
  EXPECT_EQ(minimal->filter.atacom.slack_velocity, defaults.filter.atacom.slack_velocity);
  EXPECT_TRUE(minimal->filter.atacom.drift_clipping);
  EXPECT_FALSE(minimal->lambda_c_given);
  EXPECT_EQ(minimal->filter.guard_gamma, 0.5);
  EXPECT_EQ(minimal->filter.guard_curvature, 2.0);
  EXPECT_EQ(minimal->filter.stale_after_s, 0.1);
  EXPECT_EQ(minimal->velocity_scale, 1.0);
  EXPECT_EQ(minimal->deceleration_radps2, 10);
  EXPECT_EQ(minimal->rows.joint_margin_rad, 0);
  EXPECT_TRUE(minimal->rows.scene_links.empty());
  EXPECT_EQ(minimal->filter.perception_trust_s, 0.1);
  EXPECT_EQ(minimal->filter.perception_brake_s, 0.5);
  EXPECT_EQ(minimal->filter.object_speed_max_mps, 0.5);
  // every optional key given
  const std::string all = "format: tangent/filter\nversion: 1\nrate_hz: 125\nslack: soft_corner\n"
                          "beta: {joint_limit: 3, scene: 4, self_collision: 5, link_point: 6}\ntau: 0.01\n"
                          "slack_velocity: 7\nlambda_c: 80\ndrift_clipping: false\nguard: {gamma: 0, curvature: 0.5}\n"
                          "stale_after: 0.25\nvelocity_scale: 0.5\ndeceleration: 4\njoint_margin: 0.1\n"
                          "scene_links: [a, b]\nself_collision: {margin: 0.02, pairs: [[a, b]]}\n"
                          "link_points:\n  - {name: p, link: l, point: [0.1, 0.2, 0.3], axis: y, max: -0.5}\n"
                          "perception: {trust_age: 0.05, brake_age: 0.2, object_speed_max: 0.3}\n";
  const auto f = parseFilterFile(all, "all.yaml");
  ASSERT_TRUE(f.ok()) << f.message();
  EXPECT_EQ(f->rate_hz, 125);
  EXPECT_EQ(f->filter.atacom.slack, SlackFunction::kSoftCorner);
  EXPECT_EQ(f->filter.beta_joint, 3);
  EXPECT_EQ(f->filter.beta_scene, 4);
  EXPECT_EQ(f->filter.beta_self, 5);
  EXPECT_EQ(f->filter.beta_point, 6);
  EXPECT_EQ(f->filter.atacom.tau, 0.01);
  EXPECT_EQ(f->filter.atacom.slack_velocity, 7);
  EXPECT_TRUE(f->lambda_c_given);
  EXPECT_EQ(f->filter.atacom.lambda_c, 80);
  EXPECT_FALSE(f->filter.atacom.drift_clipping);
  EXPECT_EQ(f->filter.guard_gamma, 0) << "0 switches the guard off and is allowed";
  EXPECT_EQ(f->filter.guard_curvature, 0.5);
  EXPECT_EQ(f->filter.stale_after_s, 0.25);
  EXPECT_EQ(f->velocity_scale, 0.5);
  EXPECT_EQ(f->deceleration_radps2, 4);
  EXPECT_EQ(f->rows.joint_margin_rad, 0.1);
  EXPECT_EQ(f->rows.scene_links, (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(f->rows.self_collision_margin_m, 0.02);
  ASSERT_EQ(f->rows.self_collision_pairs.size(), 1u);
  ASSERT_EQ(f->rows.link_points.size(), 1u);
  EXPECT_EQ(f->rows.link_points[0].point_link_m, Eigen::Vector3d(0.1, 0.2, 0.3));
  EXPECT_EQ(f->rows.link_points[0].axis, 1);
  EXPECT_EQ(f->rows.link_points[0].bound_m, -0.5);
  EXPECT_TRUE(f->rows.link_points[0].upper);
  EXPECT_EQ(f->filter.perception_trust_s, 0.05);
  EXPECT_EQ(f->filter.perception_brake_s, 0.2);
  EXPECT_EQ(f->filter.object_speed_max_mps, 0.3);
  // linear slack
  const auto linear = parseFilterFile("format: tangent/filter\nversion: 1\nrate_hz: 60\nslack: linear\nbeta: 10\ntau: 1.0e-3\n", "l.yaml");
  ASSERT_TRUE(linear.ok()) << linear.message();
  EXPECT_EQ(linear->filter.atacom.slack, SlackFunction::kLinear);
}

struct BadFile {
  const char* name;
  std::string text;      // the whole file
  std::string expected;  // Diagnostic::str() of the first error: file:line:column: key: message
};

void PrintTo(const BadFile& b, std::ostream* os) { *os << b.name; }

class FilterConfigFileErrors : public ::testing::TestWithParam<BadFile> {};

TEST_P(FilterConfigFileErrors, NameTheFileLineColumnAndKey) {
  const BadFile& b = GetParam();
  const auto f = parseFilterFile(b.text, "bad.yaml");
  ASSERT_FALSE(f.ok()) << b.name;
  EXPECT_EQ(f.error().str(), b.expected) << f.message();
}

std::string without(const std::string& key) {
  std::string text = kRequired;
  const auto at = text.find(key + ":");
  return text.erase(at, text.find('\n', at) - at + 1);
}

INSTANTIATE_TEST_SUITE_P(
    EveryRule, FilterConfigFileErrors,
    ::testing::Values(
        BadFile{"missing_rate", without("rate_hz"), "bad.yaml:1:1: rate_hz: missing required key"},
        BadFile{"missing_slack", without("slack"), "bad.yaml:1:1: slack: missing required key"},
        BadFile{"missing_beta", without("beta"), "bad.yaml:1:1: beta: missing required key"},
        BadFile{"missing_tau", without("tau"), "bad.yaml:1:1: tau: missing required key"},
        BadFile{"wrong_format", "format: tangent/constraints\nversion: 1\nrate_hz: 60\nslack: exp\nbeta: 10\ntau: 1.0e-3\n",
                "bad.yaml:1:9: format: unknown format 'tangent/constraints' (expected 'tangent/filter')"},
        BadFile{"rate_zero", "format: tangent/filter\nversion: 1\nrate_hz: 0\nslack: exp\nbeta: 10\ntau: 1.0e-3\n",
                "bad.yaml:3:10: rate_hz: must be > 0, got 0"},
        BadFile{"unknown_slack", "format: tangent/filter\nversion: 1\nrate_hz: 60\nslack: cubic\nbeta: 10\ntau: 1.0e-3\n",
                "bad.yaml:4:8: slack: unknown slack function 'cubic' (exp, linear or soft_corner)"},
        BadFile{"beta_negative", "format: tangent/filter\nversion: 1\nrate_hz: 60\nslack: exp\nbeta: -1\ntau: 1.0e-3\n",
                "bad.yaml:5:7: beta: must be > 0, got -1"},
        BadFile{"beta_map_zero", "format: tangent/filter\nversion: 1\nrate_hz: 60\nslack: exp\nbeta: {scene: 0}\ntau: 1.0e-3\n",
                "bad.yaml:5:15: beta.scene: must be > 0, got 0"},
        BadFile{"tau_one", "format: tangent/filter\nversion: 1\nrate_hz: 60\nslack: exp\nbeta: 10\ntau: 1\n",
                "bad.yaml:6:6: tau: must be < 1"},
        BadFile{"tau_zero", "format: tangent/filter\nversion: 1\nrate_hz: 60\nslack: exp\nbeta: 10\ntau: 0\n",
                "bad.yaml:6:6: tau: must be > 0, got 0"},
        BadFile{"slack_velocity_zero", kRequired + "slack_velocity: 0\n", "bad.yaml:7:17: slack_velocity: must be > 0, got 0"},
        BadFile{"lambda_c_negative", kRequired + "lambda_c: -60\n", "bad.yaml:7:11: lambda_c: must be > 0, got -60"},
        BadFile{"drift_clipping_text", kRequired + "drift_clipping: sometimes\n",
                "bad.yaml:7:17: drift_clipping: expected true or false, got 'sometimes'"},
        BadFile{"gamma_one", kRequired + "guard: {gamma: 1}\n", "bad.yaml:7:16: guard.gamma: must be in [0, 1)"},
        BadFile{"gamma_negative", kRequired + "guard: {gamma: -0.5}\n", "bad.yaml:7:16: guard.gamma: must be >= 0, got -0.5"},
        BadFile{"curvature_negative", kRequired + "guard: {curvature: -2}\n",
                "bad.yaml:7:20: guard.curvature: must be >= 0, got -2"},
        BadFile{"stale_after_zero", kRequired + "stale_after: 0\n", "bad.yaml:7:14: stale_after: must be > 0, got 0"},
        BadFile{"velocity_scale_zero", kRequired + "velocity_scale: 0\n", "bad.yaml:7:17: velocity_scale: must be > 0, got 0"},
        BadFile{"deceleration_negative", kRequired + "deceleration: -1\n", "bad.yaml:7:15: deceleration: must be > 0, got -1"},
        BadFile{"joint_margin_negative", kRequired + "joint_margin: -0.1\n",
                "bad.yaml:7:15: joint_margin: must be >= 0, got -0.1"},
        BadFile{"pair_of_three", kRequired + "self_collision:\n  pairs: [[a, b, c]]\n",
                "bad.yaml:8:11: self_collision.pairs[0]: a pair is two link names"},
        BadFile{"pairs_missing", kRequired + "self_collision: {margin: 0.01}\n",
                "bad.yaml:7:17: self_collision.pairs: missing required key"},
        BadFile{"link_point_both_bounds", kRequired + "link_points:\n  - {name: p, link: l, axis: z, min: 0, max: 1}\n",
                "bad.yaml:8:5: link_points[0]: give exactly one of min or max"},
        BadFile{"link_point_axis", kRequired + "link_points:\n  - {name: p, link: l, axis: w, min: 0}\n",
                "bad.yaml:8:30: link_points[0].axis: must be x, y or z"},
        BadFile{"perception_unknown_key", kRequired + "perception: {trust_age: 0.1, speed: 1}\n",
                "bad.yaml:7:37: perception.speed: unknown key (trust_age, brake_age or object_speed_max)"},
        BadFile{"perception_brake_not_after_trust", kRequired + "perception: {trust_age: 0.2, brake_age: 0.1}\n",
                "bad.yaml:7:41: perception.brake_age: brake_age must be > trust_age"},
        BadFile{"perception_trust_zero", kRequired + "perception: {trust_age: 0}\n",
                "bad.yaml:7:25: perception.trust_age: must be > 0, got 0"},
        BadFile{"perception_speed_negative", kRequired + "perception: {object_speed_max: -0.1}\n",
                "bad.yaml:7:32: perception.object_speed_max: must be >= 0, got -0.1"},
        BadFile{"link_point_no_name", kRequired + "link_points:\n  - {link: l, axis: z, min: 0}\n",
                "bad.yaml:8:5: link_points[0].name: missing required key"}),
    [](const ::testing::TestParamInfo<BadFile>& p) { return std::string(p.param.name); });

TEST(FilterConfigFile, ReportsEveryProblemInOnePass) {
  const auto f = parseFilterFile("format: tangent/filter\nversion: 1\nrate_hz: -1\nslack: exp\nbeta: 0\ntau: 2\nguard: {gamma: 3}\n",
                                 "many.yaml");
  ASSERT_FALSE(f.ok());
  std::vector<std::string> keys;
  for (const auto& e : f.errors()) keys.push_back(e.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"rate_hz", "beta", "tau", "guard.gamma"})) << f.message();
}

TEST(FilterConfigFile, AMissingFileSaysSo) {
  const auto f = readFilterFile("/no/such/filter.yaml");
  ASSERT_FALSE(f.ok());
  EXPECT_THAT(f.error().str(), HasSubstr("/no/such/filter.yaml:0:0: cannot open file"));
}

TEST(MakeConfig, VelocityAndBrakeLimitsComeFromTheUrdf) {
  Robot robot = loadBundled("iiwa14");
  FilterFile file = readFilterFile(kFilters + "air_hockey_iiwa14.yaml").value();
  file.velocity_scale = 0.5;
  file.deceleration_radps2 = 4;
  const FilterConfig c = makeConfig(file, robot.model);
  ASSERT_EQ(c.v_max.size(), 7);
  ASSERT_EQ(c.a_max.size(), 7);
  for (int j = 0; j < 7; ++j) {
    const auto& lim = robot.model.limits()[static_cast<std::size_t>(j)];
    EXPECT_EQ(c.v_max[j], 0.5 * lim.velocity) << j;
    EXPECT_EQ(c.a_max[j], lim.acceleration > 0 ? std::min(lim.acceleration, 4.0) : 4.0) << j;
  }
  EXPECT_EQ(c.dt_s, 1 / 50.0);
  EXPECT_EQ(c.atacom.lambda_c, 50) << "the reference default λ_c = 1/dt";
  EXPECT_TRUE(validate(c, 7).empty()) << joinDiagnostics(validate(c, 7));
}

TEST(MakeConfig, TheRateOverridesTheFileAndLambdaCFollowsUnlessGiven) {
  Robot robot = loadBundled("fr3");
  FilterFile file = readFilterFile(kFilters + "pick_fr3.yaml").value();
  FilterConfig c = makeConfig(file, robot.model, 1000);
  EXPECT_EQ(c.dt_s, 1 / 1000.0);
  EXPECT_EQ(c.atacom.lambda_c, 1000);
  // a given λ_c is kept at any rate
  file.filter.atacom.lambda_c = 25;
  file.lambda_c_given = true;
  c = makeConfig(file, robot.model, 1000);
  EXPECT_EQ(c.atacom.lambda_c, 25);
  EXPECT_EQ(makeConfig(file, robot.model).dt_s, 1 / 60.0) << "rate 0: the file's";
  // a nonsensical rate is passed on, not replaced by the file's: create() refuses it
  const FilterConfig negative = makeConfig(file, robot.model, -30);
  const Diagnostics errors = validate(negative, 7);
  ASSERT_EQ(errors.size(), 1u) << joinDiagnostics(errors);
  EXPECT_EQ(errors[0].str(), "dt_s: must be finite and > 0, got -0.0333333");
}

TEST(ValidateFilterConfig, TheShippedPresetsAndTheDefaultsPass) {
  Robot fr3 = loadBundled("fr3"), iiwa = loadBundled("iiwa14");
  EXPECT_TRUE(validate(pickPreset(fr3.model), 7).empty()) << joinDiagnostics(validate(pickPreset(fr3.model), 7));
  EXPECT_TRUE(validate(airHockeyPreset(iiwa.model), 7).empty());
  EXPECT_TRUE(validate(FilterConfig{}, 7).empty()) << "empty v_max / a_max are filled by create()";
}

struct Rule {
  const char* name;
  std::function<void(FilterConfig&)> spoil;
  std::string expected;  // Diagnostic::str(): "key: message"
};

void PrintTo(const Rule& r, std::ostream* os) { *os << r.name; }

class ValidateFilterConfigRule : public ::testing::TestWithParam<Rule> {};

// each broken field alone gives exactly one diagnostic, keyed by that field
TEST_P(ValidateFilterConfigRule, NamesTheField) {
  const Rule& rule = GetParam();
  Robot robot = loadBundled("fr3");
  FilterConfig c = pickPreset(robot.model);
  rule.spoil(c);
  const Diagnostics errors = validate(c, 7);
  ASSERT_EQ(errors.size(), 1u) << joinDiagnostics(errors);
  EXPECT_EQ(errors[0].str(), rule.expected);
  EXPECT_EQ(errors[0].file, "");
  EXPECT_EQ(errors[0].line, 0);
}

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

INSTANTIATE_TEST_SUITE_P(
    EveryRule, ValidateFilterConfigRule,
    ::testing::Values(
        Rule{"dt_zero", [](FilterConfig& c) { c.dt_s = 0; }, "dt_s: must be finite and > 0, got 0"},
        Rule{"perception_trust_nan", [](FilterConfig& c) { c.perception_trust_s = kNan; c.perception_brake_s = 1; },
             "perception_trust_s: must be finite and > 0, got nan"},
        Rule{"perception_brake_before_trust", [](FilterConfig& c) { c.perception_brake_s = c.perception_trust_s; },
             "perception_brake_s: must be finite and > perception_trust_s (0.1), got 0.1"},
        Rule{"perception_brake_inf", [](FilterConfig& c) { c.perception_brake_s = kInf; },
             "perception_brake_s: must be finite and > perception_trust_s (0.1), got inf"},
        Rule{"object_speed_negative", [](FilterConfig& c) { c.object_speed_max_mps = -1; },
             "object_speed_max_mps: must be finite and >= 0, got -1"},
        Rule{"object_speed_nan", [](FilterConfig& c) { c.object_speed_max_mps = kNan; },
             "object_speed_max_mps: must be finite and >= 0, got nan"},
        Rule{"dt_negative", [](FilterConfig& c) { c.dt_s = -0.01; }, "dt_s: must be finite and > 0, got -0.01"},
        Rule{"dt_nan", [](FilterConfig& c) { c.dt_s = kNan; }, "dt_s: must be finite and > 0, got nan"},
        Rule{"dt_inf", [](FilterConfig& c) { c.dt_s = kInf; }, "dt_s: must be finite and > 0, got inf"},
        Rule{"slack_unknown", [](FilterConfig& c) { c.atacom.slack = static_cast<SlackFunction>(7); },
             "atacom.slack: unknown slack function 7"},
        Rule{"tau_zero", [](FilterConfig& c) { c.atacom.tau = 0; }, "atacom.tau: must be in (0, 1), got 0"},
        Rule{"tau_one", [](FilterConfig& c) { c.atacom.tau = 1; }, "atacom.tau: must be in (0, 1), got 1"},
        Rule{"tau_negative", [](FilterConfig& c) { c.atacom.tau = -1e-3; }, "atacom.tau: must be in (0, 1), got -0.001"},
        Rule{"tau_nan", [](FilterConfig& c) { c.atacom.tau = kNan; }, "atacom.tau: must be in (0, 1), got nan"},
        Rule{"slack_velocity_zero", [](FilterConfig& c) { c.atacom.slack_velocity = 0; },
             "atacom.slack_velocity: must be finite and > 0, got 0"},
        Rule{"slack_velocity_inf", [](FilterConfig& c) { c.atacom.slack_velocity = kInf; },
             "atacom.slack_velocity: must be finite and > 0, got inf"},
        Rule{"lambda_c_negative", [](FilterConfig& c) { c.atacom.lambda_c = -60; },
             "atacom.lambda_c: must be finite and > 0, got -60"},
        Rule{"lambda_c_nan", [](FilterConfig& c) { c.atacom.lambda_c = kNan; }, "atacom.lambda_c: must be finite and > 0, got nan"},
        Rule{"beta_joint_zero", [](FilterConfig& c) { c.beta_joint = 0; }, "beta_joint: must be finite and > 0, got 0"},
        Rule{"beta_scene_negative", [](FilterConfig& c) { c.beta_scene = -10; }, "beta_scene: must be finite and > 0, got -10"},
        Rule{"beta_self_nan", [](FilterConfig& c) { c.beta_self = kNan; }, "beta_self: must be finite and > 0, got nan"},
        Rule{"beta_point_inf", [](FilterConfig& c) { c.beta_point = kInf; }, "beta_point: must be finite and > 0, got inf"},
        Rule{"gamma_one", [](FilterConfig& c) { c.guard_gamma = 1; }, "guard_gamma: must be in [0, 1), got 1"},
        Rule{"gamma_negative", [](FilterConfig& c) { c.guard_gamma = -0.1; }, "guard_gamma: must be in [0, 1), got -0.1"},
        Rule{"gamma_nan", [](FilterConfig& c) { c.guard_gamma = kNan; }, "guard_gamma: must be in [0, 1), got nan"},
        Rule{"curvature_negative", [](FilterConfig& c) { c.guard_curvature = -2; },
             "guard_curvature: must be finite and >= 0, got -2"},
        Rule{"curvature_inf", [](FilterConfig& c) { c.guard_curvature = kInf; },
             "guard_curvature: must be finite and >= 0, got inf"},
        Rule{"stale_after_zero", [](FilterConfig& c) { c.stale_after_s = 0; }, "stale_after_s: must be finite and > 0, got 0"},
        Rule{"stale_after_nan", [](FilterConfig& c) { c.stale_after_s = kNan; },
             "stale_after_s: must be finite and > 0, got nan"},
        Rule{"v_max_short", [](FilterConfig& c) { c.v_max.conservativeResize(6); },
             "v_max: has 6 entries, the robot has 7 joints"},
        Rule{"v_max_long", [](FilterConfig& c) { c.v_max = Eigen::VectorXd::Ones(8); },
             "v_max: has 8 entries, the robot has 7 joints"},
        Rule{"v_max_zero_entry", [](FilterConfig& c) { c.v_max[3] = 0; }, "v_max: entry 3 is 0 rad/s, must be finite and > 0"},
        Rule{"v_max_nan_entry", [](FilterConfig& c) { c.v_max[0] = kNan; }, "v_max: entry 0 is nan rad/s, must be finite and > 0"},
        Rule{"a_max_short", [](FilterConfig& c) { c.a_max = Eigen::VectorXd::Constant(1, 10); },
             "a_max: has 1 entries, the robot has 7 joints"},
        Rule{"a_max_negative_entry", [](FilterConfig& c) { c.a_max[6] = -10; },
             "a_max: entry 6 is -10 rad/s^2, must be finite and > 0"}),
    [](const ::testing::TestParamInfo<Rule>& p) { return std::string(p.param.name); });

TEST(ValidateFilterConfig, BoundaryValuesThatAreAllowed) {
  Robot robot = loadBundled("fr3");
  FilterConfig c = pickPreset(robot.model);
  c.guard_gamma = 0;      // the guard off
  c.guard_curvature = 0;  // linear prediction only
  c.atacom.tau = 0.999;
  EXPECT_TRUE(validate(c, 7).empty()) << joinDiagnostics(validate(c, 7));
}

TEST(ValidateFilterConfig, ListsEveryProblemAtOnce) {
  FilterConfig c;
  c.dt_s = 0;
  c.atacom.tau = 2;
  c.guard_gamma = 1;
  c.v_max = Eigen::VectorXd::Ones(6);
  c.a_max = Eigen::VectorXd::Zero(7);
  std::vector<std::string> keys;
  for (const auto& e : validate(c, 7)) keys.push_back(e.key);
  EXPECT_EQ(keys, (std::vector<std::string>{"dt_s", "atacom.tau", "guard_gamma", "v_max", "a_max", "a_max", "a_max", "a_max",
                                            "a_max", "a_max", "a_max"}));
}

}  // namespace
}  // namespace tangent::constraints
