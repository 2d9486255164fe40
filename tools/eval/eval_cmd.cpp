// `tangent eval air-hockey|report`: closed-loop evaluation in MuJoCo (tools/eval/README.md).
#include <algorithm>
#include <cmath>
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "filter_cmd.hpp"
#include "robot_cmd.hpp"
#include "tangent/eval/eval.hpp"

namespace tangent::tools {
namespace {

struct EvalArgs {
  std::string scene = "../shared/sim/air_hockey/iiwas/single.xml";
  std::string robot = "data/robots/iiwa14/iiwa14.yaml";
  std::string config = "data/filters/air_hockey_challenge.yaml";
  std::string output, shard, checkpoints;
  int episodes = 500, jobs = 0, trajectories = 2;
  std::uint64_t seed = 0;
  bool unsafe = false, no_report = false;
};

std::string joinErrors(const Diagnostics& errors) {
  std::string lines;
  for (const auto& e : errors) lines += (lines.empty() ? "" : "\ntangent: error: ") + e.str();
  return lines;
}

void report(const std::string& folder) {
  auto files = eval::writeReport(folder);
  if (!files) fail(joinErrors(files.errors()));
  std::cout << files->text << "wrote " << files->summary_md << ", " << files->summary_csv;
  for (const auto& p : files->plots) std::cout << ", " << p;
  std::cout << '\n';
}

void runAirHockey(const EvalArgs& a) {
  eval::AirHockeyOptions o;
  o.scene_xml = a.scene;
  o.episodes = a.episodes;
  o.seed = a.seed;
  o.unsafe = a.unsafe;
  o.jobs = a.jobs;
  o.trajectories = a.trajectories;
  o.output = a.output;
  if (!a.shard.empty()) {
    const auto slash = a.shard.find('/');
    try {
      if (slash == std::string::npos) throw std::invalid_argument("no /");
      std::size_t used = 0;
      o.shard = std::stoi(a.shard.substr(0, slash), &used);
      if (used != slash) throw std::invalid_argument("trailing");
      o.shards = std::stoi(a.shard.substr(slash + 1), &used);
      if (used != a.shard.size() - slash - 1) throw std::invalid_argument("trailing");
    } catch (const std::exception&) {
      fail("--shard: expected i/N (for example 0/4), got \"" + a.shard + "\"");
    }
  }
  if (!a.checkpoints.empty()) {
    std::string why;
    auto list = parseJointList(a.checkpoints, &why);  // a comma-separated list of numbers
    if (!list) fail("--checkpoints: " + why);
    for (double c : *list) {
      if (c != std::floor(c)) fail("--checkpoints: expected checkpoint numbers 1..5, got " + std::to_string(c));
      o.checkpoints.push_back(static_cast<int>(c) - 1);
    }
  }
  // the robot and an empty scene: the Challenge's constraints are all rows of the filter config
  auto setup = setupFilter(a.robot, a.config, constraints::ConstraintSet{}, 0);
  if (!setup) fail(joinErrors(setup.errors()));
  const constraints::RobotModel model = setup->robot.model;
  o.robot = &model;
  const std::string robot = a.robot, config = a.config;
  o.make_filter = [robot, config]() -> Result<std::unique_ptr<constraints::AtacomFilter>> {
    auto s = setupFilter(robot, config, constraints::ConstraintSet{}, 0);
    if (!s) return s.errors();
    return std::move(s->filter);
  };
  std::unique_ptr<Progress> progress;
  int shown = -1;
  auto path = eval::runAirHockey(o, [&](int done, int total) {
    if (!progress) progress = std::make_unique<Progress>(total);
    // at most one line per percent: a log of 5000 episodes stays readable
    const int percent = static_cast<int>(100L * done / std::max(1, total));
    if (done < total && (stderrIsTty() || percent != shown)) {
      shown = percent;
      progress->step(done, "air-hockey " + std::string(a.unsafe ? "unsafe" : "filtered") + " episodes");
    }
  });
  progress.reset();
  if (!path) fail(joinErrors(path.errors()));
  std::cout << "wrote " << *path << '\n';
  if (!a.no_report && o.shards == 1) report(a.output);
}

void addEvalCommand(CLI::App& app) {
  auto* eval = app.add_subcommand("eval", "Closed-loop evaluation in MuJoCo, with and without the filter");
  eval->require_subcommand(1);
  auto args = std::make_shared<EvalArgs>();

  auto* hockey = eval->add_subcommand(
      "air-hockey", "The Air Hockey Challenge's hitting task (iiwa14, Octo-like Cartesian policy, 5 checkpoints)");
  hockey->add_option("--episodes", args->episodes, "episodes per checkpoint")->capture_default_str();
  hockey->add_option("--seed", args->seed, "seed of the pucks and the policies' imperfections")->capture_default_str();
  hockey->add_flag("--unsafe", args->unsafe, "send the policy's action to the robot unfiltered (the baseline)");
  hockey->add_option("-o,--output", args->output, "output folder (episodes CSV, trajectories, summary, plots)")->required();
  hockey->add_option("--shard", args->shard, "i/N: run only the episodes e with e % N == i (then `tangent eval report`)");
  hockey->add_option("--jobs", args->jobs, "worker threads (default: one per core)");
  hockey->add_option("--checkpoints", args->checkpoints, "comma-separated checkpoint numbers (default: 1,2,3,4,5)");
  hockey->add_option("--trajectories", args->trajectories, "per checkpoint, write the per-step CSV of this many first episodes")
      ->capture_default_str();
  hockey->add_option("--scene", args->scene, "the Challenge's MuJoCo scene")->capture_default_str();
  hockey->add_option("--robot", args->robot, "robot config (the iiwa14 with its sphere cover)")->capture_default_str();
  hockey->add_option("--config", args->config, "filter config")->capture_default_str();
  hockey->add_flag("--no-report", args->no_report, "do not write the summary and plots after the run");
  hockey->callback([args] { runAirHockey(*args); });

  auto* rep = eval->add_subcommand("report", "Summary table and plots of every episodes-*.csv in a folder (merges shards)");
  rep->add_option("folder", args->output, "the folder `tangent eval` wrote into")->required();
  rep->callback([args] { report(args->output); });
}

const bool registered = registerCommand("eval", addEvalCommand);

}  // namespace
}  // namespace tangent::tools
