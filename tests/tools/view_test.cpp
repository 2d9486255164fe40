// The page writer of `tangent view` (tools/view/view.cpp): what goes into the data block, read back
// with a YAML parser (JSON is YAML); the browser test (tests/view/browser_test.mjs) checks the pages.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "filter_cmd.hpp"
#include "robot_cmd.hpp"
#include "view.hpp"

namespace tangent::view {
namespace {

using namespace tangent::constraints;

std::string dataBlock(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"tangent-data\">";
  const auto a = html.find(open);
  const auto b = html.find("</script>", a);
  EXPECT_NE(a, std::string::npos);
  return html.substr(a + open.size(), b - a - open.size());
}

std::vector<float> decodeFloats(const std::string& b64) {
  std::string bytes;
  unsigned buffer = 0;
  int bits = 0;
  for (char c : b64) {
    const char* table = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const char* p = std::strchr(table, c);
    if (c == '=' || !p) break;
    buffer = (buffer << 6) | static_cast<unsigned>(p - table);
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      bytes += static_cast<char>((buffer >> bits) & 0xff);
    }
  }
  std::vector<float> out(bytes.size() / sizeof(float));
  std::memcpy(out.data(), bytes.data(), out.size() * sizeof(float));
  return out;
}

perception::SceneResult smallScene(const std::string& name) {
  perception::SceneResult r;
  perception::ObjectCloud c;
  c.id = 3;
  c.name = name;
  c.points_base = Eigen::Matrix3Xd(3, 4);
  c.points_base << 0.1, 0.2, 0.3, 0.4, -0.1, -0.2, -0.3, -0.4, 0.01, 0.02, 0.03, 0.04;
  r.clouds.push_back(c);
  perception::BoxFit f;
  f.id = 3;
  f.name = name;
  f.box.center_base = Eigen::Vector3d(0.25, -0.25, 0.025);
  f.box.size_m = Eigen::Vector3d(0.3, 0.3, 0.05);
  f.source.method = BoxSourceMethod::kHull;
  r.fits.push_back(f);
  r.table = Plane{"table", Eigen::Vector3d::UnitZ(), 0.0};
  r.warnings = {"object " + name + ": only one view", "something else"};
  return r;
}

TEST(View, SceneDataHoldsTheObjectsPointsBoxAndItsWarnings) {
  perception::SceneDescription scene;
  perception::SceneCamera cam;
  cam.model.name = "left";
  cam.model.width = 640;
  cam.model.height = 480;
  scene.cameras.push_back(cam);
  // a name that would end the script block, and quotes: the page must survive both
  const std::string name = "mug</script>\"x\"";
  auto html = scenePage(scene, smallScene(name));
  ASSERT_TRUE(html.ok()) << html.message();
  const std::string block = dataBlock(*html);
  EXPECT_EQ(block.find("</"), std::string::npos);
  const YAML::Node data = YAML::Load(block);
  EXPECT_EQ(data["kind"].as<std::string>(), "scene");
  ASSERT_EQ(data["objects"].size(), 1u);
  const YAML::Node o = data["objects"][0];
  EXPECT_EQ(o["name"].as<std::string>(), name);
  EXPECT_EQ(o["box"]["method"].as<std::string>(), "hull");
  EXPECT_NEAR(o["box"]["size"][2].as<double>(), 0.05, 1e-7);
  const auto points = decodeFloats(o["points"].as<std::string>());
  ASSERT_EQ(points.size(), 12u);
  EXPECT_FLOAT_EQ(points[3], 0.2f);   // the second point's x: (N, 3) row-major
  EXPECT_FLOAT_EQ(points[11], 0.04f);
  ASSERT_EQ(o["summary"]["warnings"].size(), 1u);  // only the warning that names it
  EXPECT_EQ(data["cameras"][0]["name"].as<std::string>(), "left");
  EXPECT_EQ(data["table"]["normal"][2].as<double>(), 1.0);
  // three.js is inlined as modules behind the import map, with its licence
  EXPECT_NE(html->find("\"three\":\"data:text/javascript;base64,"), std::string::npos);
  EXPECT_NE(html->find("three.js 0.170.0"), std::string::npos);
  EXPECT_EQ(html->find("@DATA@"), std::string::npos);
  EXPECT_EQ(html->find("@VIEWER@"), std::string::npos);
}

TEST(View, SceneCloudsAreDecimatedEvenlyToTheLimit) {
  perception::SceneResult r = smallScene("box");
  r.clouds[0].points_base = Eigen::Matrix3Xd::Ones(3, 1000);
  PageLimits limits;
  limits.cloud_points = 300;
  auto html = scenePage(perception::SceneDescription{}, r, limits);
  ASSERT_TRUE(html.ok());
  const YAML::Node data = YAML::Load(dataBlock(*html));
  EXPECT_EQ(data["stride"].as<int>(), 4);
  EXPECT_EQ(decodeFloats(data["objects"][0]["points"].as<std::string>()).size(), 3u * 250);
}

struct Fr3 {
  tools::FilterSetup setup;
  ConstraintSet scene;
  Fr3() {
    scene = readConstraintSet(TANGENT_SOURCE_DIR "/data/replay/fr3_tabletop.yaml").value();
    setup = std::move(tools::setupFilter(TANGENT_SOURCE_DIR "/data/robots/fr3/fr3.yaml",
                                         TANGENT_SOURCE_DIR "/data/filters/pick_fr3.yaml", scene, 0)
                          .value());
  }
};

std::string writeCsv(const std::string& name, const std::string& text) {
  const std::string path = testing::TempDir() + name;
  std::ofstream(path) << text;
  return path;
}

TEST(View, ReplayKeepsEveryNthStepAndTheLastAndPlotsTheTouchingRows) {
  Fr3 fr3;
  // the FR3 replay filtered at 1 kHz (tangent filter replay): about 6000 steps, the hand on the table
  tools::ReplayOptions o;
  o.robot = TANGENT_SOURCE_DIR "/data/robots/fr3/fr3.yaml";
  o.constraints = TANGENT_SOURCE_DIR "/data/replay/fr3_tabletop.yaml";
  o.config = TANGENT_SOURCE_DIR "/data/filters/pick_fr3.yaml";
  o.actions = TANGENT_SOURCE_DIR "/data/replay/fr3_into_table.csv";
  o.q0 = "0,-0.785,0,-2.356,0,1.571,0.785";
  o.rate_hz = 1000;
  o.output = testing::TempDir() + "replay_view.csv";
  std::ostringstream out, err;
  ASSERT_EQ(tools::replay(o, out, err), 0) << err.str();
  std::ifstream lines(o.output);
  long steps = -1;  // the header
  for (std::string line; std::getline(lines, line);) ++steps;
  const std::string path = o.output;
  auto html = replayPage(path, fr3.setup.robot.model, *fr3.setup.robot.spheres, fr3.scene, *fr3.setup.filter);
  ASSERT_TRUE(html.ok()) << html.message();
  const YAML::Node r = YAML::Load(dataBlock(*html))["replay"];
  ASSERT_GT(steps, 4000);
  EXPECT_EQ(r["steps"].as<long>(), steps);
  const long stride = (steps + 1999) / 2000;
  EXPECT_EQ(r["stride"].as<long>(), stride);
  const auto t = decodeFloats(r["t"].as<std::string>());
  const long kept = (steps - 1) / stride + 1 + ((steps - 1) % stride != 0);
  ASSERT_EQ(static_cast<long>(t.size()), kept);  // 0, stride, 2 stride, ... and the last
  EXPECT_NEAR(t.back(), (steps - 1) * 1e-3, 1e-5);
  EXPECT_TRUE(r["has_policy"].as<bool>() && r["has_safe"].as<bool>());
  // the hand reaches the table: its rows are plotted, with one value per kept step
  bool table = false;
  for (const auto& row : r["rows"]) {
    EXPECT_EQ(decodeFloats(row["k"].as<std::string>()).size(), t.size());
    table = table || row["name"].as<std::string>().rfind("plane table", 0) == 0;
  }
  EXPECT_TRUE(table);
  // poses: 3x4 per drawn link per kept step
  const std::size_t links = YAML::Load(dataBlock(*html))["robot"]["links"].size();
  EXPECT_EQ(decodeFloats(r["poses"].as<std::string>()).size(), t.size() * links * 12);
}

TEST(View, ReplayErrorsNameTheFileLineAndColumn) {
  Fr3 fr3;
  const auto& model = fr3.setup.robot.model;
  auto run = [&](const std::string& name, const std::string& text) {
    return replayPage(writeCsv(name, text), model, *fr3.setup.robot.spheres, fr3.scene, *fr3.setup.filter);
  };
  auto missing = run("missing.csv", "t,q_0,q_1\n0,0,0\n");
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no column q_2"), std::string::npos);
  auto bad = run("bad.csv", "t,q_0,q_1,q_2,q_3,q_4,q_5,q_6\n0,0,-0.785,0,-2.356,0,1.571,0.785\n0.1,0,nan,0,-2.356,0,1.571,0.785\n");
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().line, 3);
  EXPECT_EQ(bad.error().column, 3);
  EXPECT_EQ(bad.error().key, "q_1");
  // outside the joint limits is drawn (an unfiltered replay goes there), its joint row violated
  auto outside = run("outside.csv", "t,q_0,q_1,q_2,q_3,q_4,q_5,q_6\n0,0,-0.785,0,0.5,0,1.571,0.785\n");
  ASSERT_TRUE(outside.ok()) << outside.message();
  EXPECT_NE(outside->find("joint_limit fr3_joint4"), std::string::npos);
}

TEST(View, RobotPageRefusesAConfigurationOutsideTheLimits) {
  auto robot = tools::loadRobot(TANGENT_SOURCE_DIR "/data/robots/fr3/fr3.yaml", {}, "");
  ASSERT_TRUE(robot.ok());
  Eigen::VectorXd q(7);
  q << 0, -0.785, 0, -2.356, 0, 1.571, 0.785;
  EXPECT_TRUE(robotPage(robot->model, *robot->spheres, q, {}).ok());
  q[3] = 5.0;
  auto bad = robotPage(robot->model, *robot->spheres, q, {});
  ASSERT_FALSE(bad.ok());
  EXPECT_EQ(bad.error().key, "q");
}

}  // namespace
}  // namespace tangent::view
