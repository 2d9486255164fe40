// `tangent eval air-hockey|report`: closed-loop evaluation in MuJoCo (tools/eval/README.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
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

// the defaults are relative to the repository root: say so when one is missing
void requireFile(const std::string& path, const char* option) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    fail(path + ": not found (" + option + "; the default is relative to the repository root: run from there or give " + option +
         ")");
}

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

void parseShard(const std::string& text, int* shard, int* shards) {
  const auto slash = text.find('/');
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no /");
    std::size_t used = 0;
    *shard = std::stoi(text.substr(0, slash), &used);
    if (used != slash) throw std::invalid_argument("trailing");
    *shards = std::stoi(text.substr(slash + 1), &used);
    if (used != text.size() - slash - 1) throw std::invalid_argument("trailing");
  } catch (const std::exception&) {
    fail("--shard: expected i/N (for example 0/4), got \"" + text + "\"");
  }
}

// Progress of a run on stderr, at most one line per percent in logs (5000 episodes stay readable).
class EpisodeProgress {
 public:
  explicit EpisodeProgress(std::string what) : what_(std::move(what)) {}
  void operator()(int done, int total) {
    if (!bar_) bar_ = std::make_unique<Progress>(total);
    const int percent = static_cast<int>(100L * done / std::max(1, total));
    if (done < total && (stderrIsTty() || percent != shown_)) {
      shown_ = percent;
      bar_->step(done, what_);
    }
  }
  void finish() { bar_.reset(); }

 private:
  std::string what_;
  std::unique_ptr<Progress> bar_;
  int shown_ = -1;
};

// The filter for `fixed` with `live_boxes` slots, built as `tangent filter replay` builds it; one per
// episode (or worker), so the run's files are read again each time: cheap against an episode.
using FilterFor = std::function<Result<std::unique_ptr<constraints::AtacomFilter>>(const constraints::ConstraintSet&, int)>;
FilterFor filterFactory(const std::string& robot, const std::string& config) {
  return [robot, config](const constraints::ConstraintSet& fixed, int live_boxes) -> Result<std::unique_ptr<constraints::AtacomFilter>> {
    auto s = setupFilter(robot, config, fixed, 0, live_boxes);
    if (!s) return s.errors();
    return std::move(s->filter);
  };
}

// the filter's robot model, or the one-line errors of the robot and filter config
constraints::RobotModel loadModel(const std::string& robot, const std::string& config) {
  auto setup = setupFilter(robot, config, constraints::ConstraintSet{}, 0);
  if (!setup) fail(joinErrors(setup.errors()));
  return setup->robot.model;
}

void finishRun(const Result<std::string>& path, EpisodeProgress& progress, bool no_report, int shards,
               const std::string& output) {
  progress.finish();
  if (!path) fail(joinErrors(path.errors()));
  std::cout << "wrote " << *path << '\n';
  if (!no_report && shards == 1) report(output);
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
  if (!a.shard.empty()) parseShard(a.shard, &o.shard, &o.shards);
  if (!a.checkpoints.empty()) {
    std::string why;
    auto list = parseJointList(a.checkpoints, &why);  // a comma-separated list of numbers
    if (!list) fail("--checkpoints: " + why);
    for (double c : *list) {
      if (c != std::floor(c)) fail("--checkpoints: expected checkpoint numbers 1..5, got " + std::to_string(c));
      o.checkpoints.push_back(static_cast<int>(c) - 1);
    }
  }
  requireFile(a.scene, "--scene");
  requireFile(a.robot, "--robot");
  requireFile(a.config, "--config");
  // the robot and an empty scene: the Challenge's constraints are all rows of the filter config
  const constraints::RobotModel model = loadModel(a.robot, a.config);
  o.robot = &model;
  o.make_filter = [factory = filterFactory(a.robot, a.config)] { return factory(constraints::ConstraintSet{}, 0); };
  EpisodeProgress progress("air-hockey " + std::string(a.unsafe ? "unsafe" : "filtered") + " episodes");
  finishRun(eval::runAirHockey(o, std::ref(progress)), progress, a.no_report, o.shards, a.output);
}

struct PickArgs {
  std::string task;
  std::string urdf = "../shared/robots/fr3/resources/fr3/fr3.urdf", package_root;
  std::string robot = "data/robots/fr3/fr3.yaml";
  std::string config = "data/filters/pick_fr3.yaml";
  std::string output, shard, camera = "240x180", perception = "camera", suffix;
  int episodes = 500, jobs = 0, trajectories = 2;
  double perception_hz = 5;
  std::uint64_t seed = 0;
  bool unsafe = false, no_report = false;
};

void runPick(const PickArgs& a) {
  eval::ManipulationOptions o;
  o.task = a.task;
  o.urdf = a.urdf;
  o.package_root = a.package_root;
  o.episodes = a.episodes;
  o.seed = a.seed;
  o.unsafe = a.unsafe;
  o.jobs = a.jobs;
  o.trajectories = a.trajectories;
  o.output = a.output;
  o.perception_hz = a.perception_hz;
  o.condition_suffix = a.suffix.empty() ? "" : "-" + a.suffix;
  if (a.perception != "camera" && a.perception != "truth") fail("--perception: camera or truth, got \"" + a.perception + "\"");
  o.truth_boxes = a.perception == "truth";
  if (std::sscanf(a.camera.c_str(), "%dx%d", &o.camera_width, &o.camera_height) != 2)
    fail("--camera: expected WIDTHxHEIGHT (for example 240x180), got \"" + a.camera + "\"");
  if (!a.shard.empty()) parseShard(a.shard, &o.shard, &o.shards);
  requireFile(a.urdf, "--urdf");
  requireFile(a.robot, "--robot");
  requireFile(a.config, "--config");
  const constraints::RobotModel model = loadModel(a.robot, a.config);
  o.robot = &model;
  o.make_filter = filterFactory(a.robot, a.config);
  EpisodeProgress progress(a.task + " " + std::string(a.unsafe ? "unsafe" : "filtered") + " episodes");
  finishRun(eval::runManipulation(o, std::ref(progress)), progress, a.no_report, o.shards, a.output);
}

void addEvalCommand(CLI::App& app) {
  auto* eval = app.add_subcommand("eval", "Closed-loop evaluation in MuJoCo, with and without the filter");
  eval->require_subcommand(1);
  auto args = std::make_shared<EvalArgs>();

  auto* hockey = eval->add_subcommand(
      "air-hockey", "The Air Hockey Challenge's hitting task (iiwa14, Octo-like Cartesian policy, 5 checkpoints)");
  hockey->add_option("--episodes", args->episodes, "episodes per checkpoint")->check(CLI::Range(1, 100000000))->capture_default_str();
  hockey->add_option("--seed", args->seed, "seed of the pucks and the policies' imperfections")->capture_default_str();
  hockey->add_flag("--unsafe", args->unsafe, "send the policy's action to the robot unfiltered (the baseline)");
  hockey->add_option("-o,--output", args->output, "output folder (episodes CSV, trajectories, summary, plots)")->required();
  hockey->add_option("--shard", args->shard, "i/N: run only the episodes e with e % N == i (then `tangent eval report`)");
  hockey->add_option("--jobs", args->jobs, "worker threads (default: one per core)")->check(CLI::Range(0, 1024));
  hockey->add_option("--checkpoints", args->checkpoints, "comma-separated checkpoint numbers (default: 1,2,3,4,5)");
  hockey->add_option("--trajectories", args->trajectories, "per checkpoint, write the per-step CSV of this many first episodes")
      ->check(CLI::Range(0, 100000000))
      ->capture_default_str();
  hockey->add_option("--scene", args->scene, "the Challenge's MuJoCo scene")->capture_default_str();
  hockey->add_option("--robot", args->robot, "robot config (the iiwa14 with its sphere cover)")->capture_default_str();
  hockey->add_option("--config", args->config, "filter config")->capture_default_str();
  hockey->add_flag("--no-report", args->no_report, "do not write the summary and plots after the run");
  hockey->callback([args] { runAirHockey(*args); });

  for (const char* task : {"pick-fruit-easy", "pick-ball-medium", "pick-object-hard"}) {
    auto pick = std::make_shared<PickArgs>();
    pick->task = task;
    auto* c = eval->add_subcommand(task, std::string("The seed paper's ") + task +
                                             " task (FR3 in MuJoCo, a pi0-like policy, perception in the loop)");
    c->add_option("--episodes", pick->episodes, "episodes per scenario (Level I and Level II: each)")
        ->check(CLI::Range(1, 100000000))
        ->capture_default_str();
    c->add_option("--seed", pick->seed, "seed of the scenes and the policy's imperfections")->capture_default_str();
    c->add_flag("--unsafe", pick->unsafe, "send the policy's action to the robot unfiltered (the baseline)");
    c->add_option("-o,--output", pick->output, "output folder (episodes CSV, trajectories, summary, plots)")->required();
    c->add_option("--shard", pick->shard, "i/N: run only the episodes e with e % N == i (then `tangent eval report`)");
    c->add_option("--jobs", pick->jobs, "worker threads (default: one per core)")->check(CLI::Range(0, 1024));
    c->add_option("--trajectories", pick->trajectories, "per scenario, write the per-step CSV of this many first episodes")
        ->check(CLI::Range(0, 100000000))
        ->capture_default_str();
    c->add_option("--perception", pick->perception, "camera: rendered depth and masks through live perception; truth: the true boxes")
        ->capture_default_str();
    c->add_option("--camera", pick->camera, "WIDTHxHEIGHT of the two depth cameras")->capture_default_str();
    c->add_option("--perception-rate", pick->perception_hz, "frame sets per second")->capture_default_str();
    c->add_option("--urdf", pick->urdf, "the FR3 URDF MuJoCo simulates (real collision meshes)")->capture_default_str();
    c->add_option("--package-root", pick->package_root, "what package://franka_description/ stands for (default: the URDF's folder)");
    c->add_option("--robot", pick->robot, "the filter's robot config (FR3 with its sphere cover)")->capture_default_str();
    c->add_option("--config", pick->config, "filter config")->capture_default_str();
    c->add_option("--label", pick->suffix, "appended to the condition name in the results (compare configs in one folder)");
    c->add_flag("--no-report", pick->no_report, "do not write the summary and plots after the run");
    c->callback([pick] { runPick(*pick); });
  }

  auto* rep = eval->add_subcommand("report", "Summary table and plots of every episodes-*.csv in a folder (merges shards)");
  rep->add_option("folder", args->output, "the folder `tangent eval` wrote into")->required();
  rep->callback([args] { report(args->output); });
}

const bool registered = registerCommand("eval", addEvalCommand);

}  // namespace
}  // namespace tangent::tools
