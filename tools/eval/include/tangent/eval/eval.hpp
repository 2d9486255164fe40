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

struct ReportFiles {
  std::string summary_md, summary_csv;
  std::vector<std::string> plots;
  std::string text;  // the summary table as printed
};
// Reads every OUTPUT/episodes-*.csv (all tasks, conditions and shards) and writes summary.md,
// summary.csv and plots/*.png beside them.
Result<ReportFiles> writeReport(const std::string& folder);

}  // namespace tangent::eval
