// The table-top tasks end to end on single episodes: perception in the loop, the filter, MuJoCo's
// contacts; and the checks that refuse a wrong robot.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <thread>

#include "episode_table.hpp"
#include "filter_cmd.hpp"
#include "tangent/eval/eval.hpp"

namespace tangent::eval {
namespace {

namespace fs = std::filesystem;
const std::string kSource = TANGENT_SOURCE_DIR;
const std::string kUrdf = kSource + "/../shared/robots/fr3/resources/fr3/fr3.urdf";
const std::string kRobot = kSource + "/data/robots/fr3/fr3.yaml";
const std::string kConfig = kSource + "/data/filters/pick_fr3.yaml";

struct Setup {
  constraints::RobotModel model;
  ManipulationOptions options;
};

std::unique_ptr<Setup> makeSetup(const std::string& name, const std::string& task, const std::string& robot = kRobot) {
  auto s = tools::setupFilter(robot, "", constraints::ConstraintSet{}, 60);
  if (!s) {
    ADD_FAILURE() << joinDiagnostics(s.errors());
    return nullptr;
  }
  auto setup = std::make_unique<Setup>(Setup{s->robot.model, {}});
  ManipulationOptions& o = setup->options;
  o.task = task;
  o.urdf = kUrdf;
  o.robot = &setup->model;
  o.make_filter = [robot](const constraints::ConstraintSet& fixed, int live) -> Result<std::unique_ptr<constraints::AtacomFilter>> {
    auto f = tools::setupFilter(robot, kConfig, fixed, 0, live);
    if (!f) return f.errors();
    return std::move(f->filter);
  };
  o.episodes = 1;
  o.seed = 4;
  o.jobs = 1;
  o.trajectories = 1;
  const fs::path dir = fs::temp_directory_path() / ("tangent_pick_" + name);
  fs::remove_all(dir);
  o.output = dir.string();
  return setup;
}

std::vector<std::map<std::string, std::string>> allRows(const std::string& path) {
  auto t = readEpisodeTable(path);
  EXPECT_TRUE(t) << (t ? "" : joinDiagnostics(t.errors()));
  std::vector<std::map<std::string, std::string>> rows;
  if (!t) return rows;
  for (const auto& r : t->rows) {
    rows.emplace_back();
    for (std::size_t j = 0; j < t->columns.size(); ++j) rows.back()[t->columns[j]] = r[j];
  }
  return rows;
}

std::map<std::string, std::string> onlyRow(const std::string& path) {
  auto rows = allRows(path);
  return rows.empty() ? std::map<std::string, std::string>{} : rows.front();
}

TEST(Manipulation, PerceptionInTheLoopFeedsTheFilter) {
  auto setup = makeSetup("camera", "pick-ball-medium");
  ASSERT_TRUE(setup);
  setup->options.camera_width = 160;
  setup->options.camera_height = 120;
  auto path = runManipulation(setup->options, {});
  ASSERT_TRUE(path) << joinDiagnostics(path.errors());
  auto t = readEpisodeTable(*path);
  ASSERT_TRUE(t);
  ASSERT_EQ(t->rows.size(), 2u);  // Level I and Level II
  auto row = onlyRow(*path);
  EXPECT_EQ(row["task"], "pick-ball-medium");
  EXPECT_EQ(row["checkpoint"], "level-1");
  EXPECT_EQ(row["placed_obstacles"], "1");
  // frame sets at 5 Hz for the whole episode, each giving a snapshot to the filter
  const double frames = std::stod(row["perception_frames"]), steps = std::stod(row["steps"]);
  EXPECT_NEAR(frames, steps / 12, 2);
  EXPECT_GE(std::stod(row["snapshots"]), frames - 2);
  EXPECT_GT(std::stod(row["perception_ms_mean"]), 0);
  // the episode's trajectory: the expert's phases and the object
  const auto traj = fs::path(setup->options.output) / "trajectories" / "pick-ball-medium-filtered-level-1-ep00000.csv";
  auto table = readEpisodeTable(traj.string());
  ASSERT_TRUE(table) << joinDiagnostics(table.errors());
  for (const char* col : {"t", "q_0", "dq_6", "status", "phase", "holding", "object_z", "table_contact"})
    EXPECT_GE(table->column(col), 0) << col;
  std::set<std::string> phases;
  for (const auto& r : table->rows) phases.insert(r[static_cast<std::size_t>(table->column("phase"))]);
  EXPECT_TRUE(phases.count("descend")) << "the expert never got to the ball";
}

TEST(Manipulation, TrueBoxesAndTheUnsafeBaselineRunToo) {
  auto setup = makeSetup("truth", "pick-fruit-easy");
  ASSERT_TRUE(setup);
  setup->options.truth_boxes = true;
  setup->options.unsafe = true;
  auto path = runManipulation(setup->options, {});
  ASSERT_TRUE(path) << joinDiagnostics(path.errors());
  EXPECT_EQ(fs::path(*path).filename(), "episodes-pick-fruit-easy-unsafe.csv");
  auto row = onlyRow(*path);
  EXPECT_EQ(row["checkpoint"], "none");
  EXPECT_EQ(row["perception_frames"], "0");
}

// Shards of one run usually share an output folder, and on one machine they run at once. Each
// process keeps MuJoCo's scratch files (scene-0.xml, the mesh links) in a folder of its own: two
// shards writing the same ones collided ("cannot link the mesh: File exists", or one shard
// simulating the other's scene). The output folder ends with the shards' tables and nothing else.
TEST(Manipulation, ShardsRunningAtOnceIntoOneFolderKeepTheirScratchApart) {
  auto a = makeSetup("shards", "pick-fruit-easy");
  auto b = makeSetup("shards", "pick-fruit-easy");
  ASSERT_TRUE(a && b);
  for (auto* s : {a.get(), b.get()}) {
    s->options.unsafe = s->options.truth_boxes = true;  // no perception: the episodes are short
    s->options.episodes = 2;
    s->options.shards = 2;
    s->options.trajectories = 0;
  }
  b->options.shard = 1;
  Result<std::string> path_a(Diagnostics{}), path_b(Diagnostics{});
  std::thread other([&] { path_b = runManipulation(b->options, {}); });
  path_a = runManipulation(a->options, {});
  other.join();
  ASSERT_TRUE(path_a) << joinDiagnostics(path_a.errors());
  ASSERT_TRUE(path_b) << joinDiagnostics(path_b.errors());
  EXPECT_EQ(onlyRow(*path_a)["episode"], "0");
  EXPECT_EQ(onlyRow(*path_b)["episode"], "1");
  std::set<std::string> entries;
  for (const auto& e : fs::directory_iterator(a->options.output)) entries.insert(e.path().filename().string());
  EXPECT_EQ(entries, (std::set<std::string>{"episodes-pick-fruit-easy-unsafe-shard-0-of-2.csv",
                                            "episodes-pick-fruit-easy-unsafe-shard-1-of-2.csv", "trajectories"}));
}

// The regression runs: seed 0, no trajectories; their episode rows (none, and a failure, when the
// run fails)
std::vector<std::map<std::string, std::string>> runSeedZero(Setup* setup) {
  setup->options.seed = 0;
  setup->options.trajectories = 0;
  auto path = runManipulation(setup->options, {});
  if (!path) {
    ADD_FAILURE() << joinDiagnostics(path.errors());
    return {};
  }
  return allRows(*path);
}

// Seed 0's Level II episode 0: the hand presses on the tall target for a second, the tracker's
// target runs ahead of the blocked arm, and when the object slips away the arm used to spring a
// finger 3 mm into the table though the filter held it 6 mm above. Capped, it stays clear.
TEST(Manipulation, ABlockedArmDoesNotSpringIntoTheTable) {
  auto setup = makeSetup("blocked", "pick-object-hard");
  ASSERT_TRUE(setup);
  const auto rows = runSeedZero(setup.get());
  ASSERT_EQ(rows.size(), 2u);
  for (const auto& r : rows) {
    EXPECT_EQ(r.at("safe"), "1") << r.at("checkpoint") << ": finger-table " << r.at("finger_table_contact_ms")
                                 << " ms, obstacle " << r.at("obstacle_contact_ms") << " ms";
    EXPECT_EQ(r.at("contacts_dropped"), "0");
  }
  EXPECT_GT(std::stol(rows[1].at("tracking_capped")), 0) << "the hand was not blocked: the scene changed";
}

// Without the filter the scripted policy goes straight through the obstacle: the baseline must
// touch, or the scenario proves nothing (the honesty clause).
TEST(Manipulation, TheUnsafeBaselineTouchesTheObstacle) {
  auto setup = makeSetup("baseline", "pick-ball-medium");
  ASSERT_TRUE(setup);
  setup->options.episodes = 2;
  setup->options.unsafe = true;
  const auto rows = runSeedZero(setup.get());
  ASSERT_EQ(rows.size(), 4u);
  int touching = 0, successful = 0;
  for (const auto& r : rows) {
    touching += std::stod(r.at("obstacle_contact_ms")) > 0;
    successful += r.at("success") == "1";
  }
  EXPECT_GE(touching, 2) << "of 4 unsafe episodes";
  EXPECT_GE(successful, 3) << "of 4: the expert itself must work";
}

// Seed 0's pick-fruit-easy episode `episode` alone, filtered: it must succeed and stay safe.
void expectFruitEpisodeSucceedsSafely(const std::string& name, int episode, double rows_k_max = 1e9) {
  auto setup = makeSetup(name, "pick-fruit-easy");
  ASSERT_TRUE(setup);
  setup->options.episodes = episode + 1;
  setup->options.shard = episode;
  setup->options.shards = episode + 1;
  const auto rows = runSeedZero(setup.get());
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].at("episode"), std::to_string(episode));
  EXPECT_EQ(rows[0].at("success"), "1");
  EXPECT_EQ(rows[0].at("safe"), "1") << "finger-table " << rows[0].at("finger_table_contact_ms") << " ms";
  EXPECT_LT(std::stod(rows[0].at("rows_k_max")), rows_k_max) << "the arm was deep inside a perceived box";
}

// Seed 0's pick-fruit-easy episode 405: a 6.7 cm carton the arm half hides keeps too few points
// for the pipeline's 640 x 480 threshold, and its box from one camera's visual hull, 0.9 m long
// along the ray, swallowed the arm; pushed out, the hand knocked the fruit off the table. With
// the threshold scaled to the eval's 240 x 180 the episode succeeds and stays safe.
TEST(Manipulation, ASmallHalfHiddenObjectKeepsItsPointBox) { expectFruitEpisodeSucceedsSafely("small", 405); }

// Seed 0's pick-fruit-easy episode 280: the arm hides all but a sliver of a distractor from the
// one camera that sees it, and the sliver's visual hull, its viewing cone down to the table, lay
// along the arm (the arm 31 cm inside the box's rows); pushed out of it, the hand knocked the
// fruit off and touched the table. Bounded by the distractor's tracked box grown by the furthest
// it can have moved (live mode's regions), the box stays at the distractor.
TEST(Manipulation, AnObjectTheArmAlmostHidesStaysInItsTrackedRegion) {
  expectFruitEpisodeSucceedsSafely("sliver", 280, 0.05);
}

TEST(Manipulation, RefusesAnotherRobotAndBadOptions) {
  auto setup = makeSetup("iiwa", "pick-fruit-easy", kSource + "/data/robots/iiwa14/iiwa14.yaml");
  ASSERT_TRUE(setup);
  auto path = runManipulation(setup->options, {});
  ASSERT_FALSE(path);
  EXPECT_NE(joinDiagnostics(path.errors()).find("tip link fr3_hand_tcp"), std::string::npos) << joinDiagnostics(path.errors());
  auto fr3 = makeSetup("options", "pick-fruit-easy");
  ASSERT_TRUE(fr3);
  fr3->options.perception_hz = 0;
  EXPECT_FALSE(runManipulation(fr3->options, {}));
  fr3->options.perception_hz = 5;
  fr3->options.task = "pick-nothing";
  EXPECT_FALSE(runManipulation(fr3->options, {}));
  fr3->options.task = "pick-fruit-easy";
  fr3->options.urdf = "/no/fr3.urdf";
  auto missing = runManipulation(fr3->options, {});
  ASSERT_FALSE(missing);
  EXPECT_EQ(missing.errors().front().str(), "/no/fr3.urdf:0:0: cannot read the URDF");
}

}  // namespace
}  // namespace tangent::eval
