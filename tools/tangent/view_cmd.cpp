// `tangent view scene|robot|replay`: the 3D HTML pages (tools/view/README.md).
#include <iostream>
#include <memory>

#include "cli_common.hpp"
#include "filter_cmd.hpp"
#include "robot_cmd.hpp"
#include "tangent/constraints/sphere_fitter.hpp"
#include "tangent/perception/pipeline.hpp"
#include "tangent/perception/scene_description.hpp"
#include "view.hpp"

namespace tangent::tools {
namespace {

void wrote(const std::string& html, const std::string& path) {
  if (auto e = view::savePage(html, path); !e.empty()) fail(e.front().str());
  std::cout << "wrote " << path << " (" << (html.size() + 512 * 1024) / (1024 * 1024) << " MB)\n";
}

struct ViewArgs {
  std::string scene, robot, constraints, config, csv, q, spheres, output;
  int object_stride = 1;
  bool no_stats = false;
};

void viewScene(const ViewArgs& a) {
  auto scene = perception::readSceneDescription(a.scene);
  if (!scene) fail(scene.errors().front().str());
  auto views = perception::loadViews(*scene);
  if (!views) fail(views.errors().front().str());
  perception::PipelineOptions options;
  options.object_stride_px = a.object_stride;
  options.source_scene = a.scene;
  auto result = perception::runScenePipeline(*scene, *views, options);
  if (!result) fail(result.errors().front().str());
  auto html = view::scenePage(*scene, *result);
  if (!html) fail(html.errors().front().str());
  wrote(*html, a.output);
}

void viewRobot(const ViewArgs& a) {
  auto robot = loadRobot(a.robot, {}, a.spheres);
  if (!robot) fail(robot.errors().front().str());
  if (!robot->spheres) fail(a.robot + ": no sphere cover (give --spheres or a robot config with spheres:)");
  const auto& model = robot->model;
  Eigen::VectorXd q(model.dof());
  if (a.q.empty()) {
    // zero where the limits allow it, else the middle of the range
    for (int i = 0; i < model.dof(); ++i) {
      const auto& l = model.limits()[static_cast<std::size_t>(i)];
      q[i] = (l.lower <= 0 && l.upper >= 0) ? 0.0 : 0.5 * (l.lower + l.upper);
    }
  } else {
    std::string why;
    auto parsed = parseJointList(a.q, &why);
    if (!parsed) fail(why);
    q = *parsed;
  }
  if (auto why = model.checkConfiguration(q); !why.empty()) fail("--q: " + why);
  std::vector<constraints::LinkCoverStats> stats = robot->spheres->stats;
  if (!a.no_stats) {
    // coverage and excess measured here against the model's meshes, as `tangent spheres --score`
    constraints::SphereFitOptions options;
    options.tolerance_m = robot->spheres->tolerance_m > 0 ? robot->spheres->tolerance_m : 0.001;
    auto scored = constraints::scoreCover(model, *robot->spheres, options);
    if (scored) stats = std::move(scored).value();
    else std::cerr << "warning: no coverage figures: " << scored.errors().front().str() << '\n';
  }
  auto html = view::robotPage(model, *robot->spheres, q, stats);
  if (!html) fail(html.errors().front().str());
  wrote(*html, a.output);
}

void viewReplay(const ViewArgs& a) {
  auto scene = constraints::readConstraintSet(a.constraints);
  if (!scene) fail(scene.errors().front().str());
  auto setup = setupFilter(a.robot, a.config, *scene, 0);
  if (!setup) fail(setup.errors().front().str());
  auto html = view::replayPage(a.csv, setup->robot.model, *setup->robot.spheres, *scene, *setup->filter);
  if (!html) fail(html.errors().front().str());
  wrote(*html, a.output);
}

void addViewCommand(CLI::App& app) {
  auto* view = app.add_subcommand("view", "3D HTML pages (three.js inlined, no network needed): a scene, a robot's "
                                          "sphere cover, a filter replay");
  view->require_subcommand(1);
  auto args = std::make_shared<ViewArgs>();

  auto* scene = view->add_subcommand("scene", "The scene pipeline's result: fused clouds, boxes by how they were made, "
                                              "table, workspace, cameras; click an object for its summary row");
  scene->add_option("SCENE", args->scene, "scene folder or its scene.yaml")->required();
  scene->add_option("--object-stride", args->object_stride, "lift every n-th object pixel (1: all, as tangent scene)")
      ->check(CLI::Range(1, 8));
  scene->add_option("-o,--output", args->output, "HTML file to write")->required();
  scene->callback([args] { viewScene(*args); });

  auto* robot = view->add_subcommand("robot", "Link meshes and the sphere cover at a configuration; hover a link for "
                                              "its coverage and excess volume");
  robot->add_option("ROBOT", args->robot, "robot config (tangent/robot YAML) or URDF")->required();
  robot->add_option("--spheres", args->spheres, "sphere cover YAML (default: the config's)");
  robot->add_option("--q", args->q, "joint positions \"q1,...,qn\" (default: zero, or mid-range)");
  robot->add_flag("--no-stats", args->no_stats, "do not measure coverage against the meshes (faster)");
  robot->add_option("-o,--output", args->output, "HTML file to write")->required();
  robot->callback([args] { viewRobot(*args); });

  auto* replay = view->add_subcommand("replay", "The robot along a replay CSV (filter replay, live) with a time slider, "
                                                "joint velocities, the touching rows and the status over time");
  replay->add_option("CSV", args->csv, "the CSV (columns t, q_0.., and a_*, dq_*, status when present)")->required();
  replay->add_option("--robot", args->robot, "robot config with a sphere cover")->required();
  replay->add_option("--constraints", args->constraints, "constraint set YAML")->required();
  replay->add_option("--config", args->config, "filter config (for the rows and τ; default: built-in)");
  replay->add_option("-o,--output", args->output, "HTML file to write")->required();
  replay->callback([args] { viewReplay(*args); });
}

[[maybe_unused]] const bool registered = registerCommand("view", addViewCommand);

}  // namespace
}  // namespace tangent::tools
