#pragma once
// `tangent eval`: the seed paper's experiments in closed loop in MuJoCo, with and without the filter
// (tools/eval/README.md). The library knows MuJoCo; tangent::constraints does not. The filter comes
// in through a factory, so that the CLI builds it exactly as `tangent filter replay` does.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/constraints/robot_model.hpp"
#include "tangent/core/diagnostic.hpp"

namespace tangent::eval {

// One imitation-learned "checkpoint": the scripted expert made imperfect the way behaviour cloning
// is. quality 0 is an early checkpoint, 1 the best one; every imperfection shrinks with it.
struct Checkpoint {
  std::string name;
  double quality = 1;
};
const std::vector<Checkpoint>& airHockeyCheckpoints();

using FilterFactory = std::function<Result<std::unique_ptr<constraints::AtacomFilter>>()>;
// (episodes finished, episodes in this run)
using ProgressFn = std::function<void(int done, int total)>;

struct AirHockeyOptions {
  std::string scene_xml;                        // the Challenge's iiwas/single.xml
  const constraints::RobotModel* robot = nullptr;  // iiwa14: the policy's Cartesian map and the filter's model
  FilterFactory make_filter;                    // one filter per worker thread
  int episodes = 500;                           // per checkpoint
  std::uint64_t seed = 0;
  bool unsafe = false;                          // the policy's action goes to the robot unfiltered
  std::vector<int> checkpoints;                 // indices into airHockeyCheckpoints(); empty: all
  int shard = 0, shards = 1;                    // this run does the episodes e with e % shards == shard
  int jobs = 0;                                 // worker threads; 0: one per core
  int trajectories = 2;                         // per checkpoint: per-step CSVs of the first episodes
  std::string output;                           // folder
};

// Runs the episodes and writes OUTPUT/episodes-air-hockey-<condition>[-shard-i-of-n].csv (one row
// per episode) and the trajectories under OUTPUT/trajectories/. Returns the episodes CSV's path.
Result<std::string> runAirHockey(const AirHockeyOptions& options, const ProgressFn& progress);

// The table-top tasks (FR3): pick-fruit-easy, pick-ball-medium, pick-object-hard.
struct ManipulationOptions {
  std::string task;
  std::string urdf;          // the FR3 that MuJoCo simulates (its real collision meshes)
  std::string package_root;  // what package://franka_description/ stands for (default: the URDF's folder)
  const constraints::RobotModel* robot = nullptr;  // the filter's FR3 (the policy's kinematics too)
  // the filter for the fixed constraints (the table perception found, or the true scene) with
  // `live_boxes` slots for perceived boxes; one per episode
  std::function<Result<std::unique_ptr<constraints::AtacomFilter>>(const constraints::ConstraintSet& fixed, int live_boxes)>
      make_filter;
  int episodes = 500;        // per scenario (Level I / Level II; pick-fruit-easy has one)
  std::uint64_t seed = 0;
  bool unsafe = false;
  bool truth_boxes = false;  // the filter gets the true boxes instead of perceived ones
  int camera_width = 240, camera_height = 180;
  double perception_hz = 5;
  int shard = 0, shards = 1, jobs = 0, trajectories = 2;
  std::string output;
  std::string condition_suffix;  // appended to the condition name ("filtered-hand-only", say)
};
bool isManipulationTaskName(const std::string& task);
Result<std::string> runManipulation(const ManipulationOptions& options, const ProgressFn& progress);

struct ReportFiles {
  std::string summary_md, summary_csv;
  std::vector<std::string> plots;
  std::string text;  // the summary table as printed
};
// Reads every OUTPUT/episodes-*.csv (all tasks, conditions and shards) and writes summary.md,
// summary.csv and plots/*.png beside them.
Result<ReportFiles> writeReport(const std::string& folder);

}  // namespace tangent::eval
