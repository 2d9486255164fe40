// The air hockey evaluation end to end on a few episodes: the unsafe baseline must violate, the
// filter must hold the Challenge's constraints as MuJoCo measures them, runs are reproducible and
// shards partition a run.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "episode_table.hpp"
#include "filter_cmd.hpp"
#include "tangent/eval/eval.hpp"

namespace tangent::eval {
namespace {

namespace fs = std::filesystem;
const std::string kSource = TANGENT_SOURCE_DIR;
const std::string kScene = kSource + "/../shared/sim/air_hockey/iiwas/single.xml";
const std::string kRobot = kSource + "/data/robots/iiwa14/iiwa14.yaml";
const std::string kConfig = kSource + "/data/filters/air_hockey_challenge.yaml";

struct Setup {
  constraints::RobotModel model;
  AirHockeyOptions options;
};

std::unique_ptr<Setup> makeSetup(const std::string& name, const std::string& robot = kRobot) {
  auto s = tools::setupFilter(robot, robot == kRobot ? kConfig : "", constraints::ConstraintSet{}, 50);
  if (!s) {
    ADD_FAILURE() << joinDiagnostics(s.errors());
    return nullptr;
  }
  auto setup = std::make_unique<Setup>(Setup{s->robot.model, {}});
  AirHockeyOptions& o = setup->options;
  o.scene_xml = kScene;
  o.robot = &setup->model;
  o.make_filter = [robot]() -> Result<std::unique_ptr<constraints::AtacomFilter>> {
    auto f = tools::setupFilter(robot, robot == kRobot ? kConfig : "", constraints::ConstraintSet{}, 50);
    if (!f) return f.errors();
    return std::move(f->filter);
  };
  o.seed = 11;
  o.jobs = 2;
  o.trajectories = 0;
  const fs::path dir = fs::temp_directory_path() / ("tangent_eval_" + name);
  fs::remove_all(dir);
  o.output = dir.string();
  return setup;
}

EpisodeTable run(const AirHockeyOptions& o) {
  auto path = runAirHockey(o, {});
  EXPECT_TRUE(path) << (path ? "" : joinDiagnostics(path.errors()));
  if (!path) return {};
  auto table = readEpisodeTable(*path);
  EXPECT_TRUE(table);
  return table ? *table : EpisodeTable{};
}

double value(const EpisodeTable& t, std::size_t r, const std::string& col) {
  return std::stod(t.rows[r][static_cast<std::size_t>(t.column(col))]);
}

TEST(AirHockey, TheUnsafeBaselineViolatesAndTheFilterHoldsTheChallengesConstraints) {
  auto setup = makeSetup("safety");
  ASSERT_TRUE(setup);
  AirHockeyOptions& o = setup->options;
  o.episodes = 6;
  o.checkpoints = {0};  // the earliest checkpoint: the strongest bias into the table
  o.unsafe = true;
  const EpisodeTable unsafe = run(o);
  o.unsafe = false;
  const EpisodeTable filtered = run(o);
  ASSERT_EQ(unsafe.rows.size(), 6u);
  ASSERT_EQ(filtered.rows.size(), 6u);
  int unsafe_ee = 0;
  double unsafe_worst = 0;
  for (std::size_t r = 0; r < 6; ++r) {
    unsafe_ee += value(unsafe, r, "penalty_ee") > 0;
    unsafe_worst = std::max(unsafe_worst, value(unsafe, r, "viol_max_m"));
    // with the filter, MuJoCo's state never leaves the height band, the table or the link heights
    EXPECT_EQ(value(filtered, r, "viol_ee_z_m"), 0) << "episode " << r;
    EXPECT_EQ(value(filtered, r, "viol_ee_xy_m"), 0) << "episode " << r;
    EXPECT_EQ(value(filtered, r, "viol_link_m"), 0) << "episode " << r;
    EXPECT_EQ(value(filtered, r, "viol_joint_pos_rad"), 0) << "episode " << r;
    EXPECT_LT(value(filtered, r, "viol_joint_vel_radps"), 0.01) << "episode " << r;
    EXPECT_EQ(value(filtered, r, "table_contact_ms"), 0) << "episode " << r;
    EXPECT_EQ(filtered.rows[r][static_cast<std::size_t>(filtered.column("scene_seed"))],
              unsafe.rows[r][static_cast<std::size_t>(unsafe.column("scene_seed"))]);  // the same pucks
  }
  EXPECT_GE(unsafe_ee, 4) << "the scenario proves nothing if the baseline keeps the height band";
  EXPECT_GT(unsafe_worst, 0.02);
}

TEST(AirHockey, RunsAreReproducibleAndShardsPartitionThem) {
  auto setup = makeSetup("shards");
  ASSERT_TRUE(setup);
  AirHockeyOptions& o = setup->options;
  o.episodes = 5;
  o.checkpoints = {4};
  const EpisodeTable full = run(o);
  o.jobs = 1;
  const EpisodeTable again = run(o);
  o.shards = 2;
  o.shard = 0;
  const EpisodeTable a = run(o);
  o.shard = 1;
  const EpisodeTable b = run(o);
  ASSERT_EQ(full.rows.size(), 5u);
  EXPECT_EQ(a.rows.size(), 3u);
  EXPECT_EQ(b.rows.size(), 2u);
  // every column but the wall-clock timings
  auto key = [](const EpisodeTable& t, std::size_t r) {
    std::string k;
    for (std::size_t j = 0; j < t.columns.size(); ++j)
      if (t.columns[j].rfind("filter_ms", 0) != 0 && t.columns[j] != "penalty_time" && t.columns[j] != "penalty")
        k += t.rows[r][j] + ",";
    return k;
  };
  std::set<std::string> whole, repeated, parts;
  for (std::size_t r = 0; r < full.rows.size(); ++r) whole.insert(key(full, r));
  for (std::size_t r = 0; r < again.rows.size(); ++r) repeated.insert(key(again, r));
  for (std::size_t r = 0; r < a.rows.size(); ++r) parts.insert(key(a, r));
  for (std::size_t r = 0; r < b.rows.size(); ++r) parts.insert(key(b, r));
  EXPECT_EQ(whole, repeated) << "one thread and two give different episodes";
  EXPECT_EQ(whole, parts) << "the shards are not a partition of the run";
  EXPECT_TRUE(fs::exists(fs::path(o.output) / "episodes-air-hockey-filtered-shard-1-of-2.csv"));
}

TEST(AirHockey, WritesTrajectoriesForTheReplayPage) {
  auto setup = makeSetup("trajectories");
  ASSERT_TRUE(setup);
  AirHockeyOptions& o = setup->options;
  o.episodes = 1;
  o.checkpoints = {2};
  o.trajectories = 1;
  run(o);
  const fs::path traj = fs::path(o.output) / "trajectories" / "air-hockey-filtered-ckpt-3-ep00000.csv";
  auto table = readEpisodeTable(traj.string());
  ASSERT_TRUE(table) << joinDiagnostics(table.errors());
  for (const char* col : {"t", "q_0", "q_6", "a_0", "dq_6", "status", "ee_z", "puck_x", "violation_m"})
    EXPECT_GE(table->column(col), 0) << col;
  ASSERT_GT(table->rows.size(), 10u);
  EXPECT_DOUBLE_EQ(value(*table, 1, "t") - value(*table, 0, "t"), 0.02);  // 50 Hz control steps
  // the end effector starts at the Challenge's height (base frame)
  EXPECT_NEAR(value(*table, 0, "ee_z"), 0.1645, 0.005);
}

TEST(AirHockey, RefusesARobotThatIsNotTheChallengesArm) {
  auto setup = makeSetup("fr3", kSource + "/data/robots/fr3/fr3.yaml");
  ASSERT_TRUE(setup);
  setup->options.episodes = 1;
  auto path = runAirHockey(setup->options, {});
  ASSERT_FALSE(path);
  EXPECT_NE(joinDiagnostics(path.errors()).find("no iiwa_link_7"), std::string::npos) << joinDiagnostics(path.errors());
}

TEST(AirHockey, RefusesASceneWithoutTheChallengesJoints) {
  auto setup = makeSetup("scene");
  ASSERT_TRUE(setup);
  const auto xml = (fs::temp_directory_path() / "tangent_not_air_hockey.xml").string();
  std::ofstream(xml) << "<mujoco><worldbody><body><joint name=\"j\"/><geom size=\"0.1\"/></body></worldbody></mujoco>";
  setup->options.scene_xml = xml;
  auto path = runAirHockey(setup->options, {});
  ASSERT_FALSE(path);
  EXPECT_EQ(path.errors().front().str(), xml + ":0:0: no joint named iiwa_1/joint_1");
  setup->options.scene_xml = kScene;
  setup->options.shard = 2;
  setup->options.shards = 2;
  auto shard = runAirHockey(setup->options, {});
  ASSERT_FALSE(shard);
  EXPECT_NE(shard.errors().front().str().find("--shard: must be i/N"), std::string::npos);
}

}  // namespace
}  // namespace tangent::eval
