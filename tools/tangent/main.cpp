// tangent: one binary, git-style subcommands.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>

#include <unistd.h>

#include "cli_common.hpp"
#include "filter_cmd.hpp"
#include "robot_cmd.hpp"
#include "spheres_cmd.hpp"
#include "validate.hpp"

#ifndef TANGENT_VERSION
#define TANGENT_VERSION "unknown"
#endif

using tangent::tools::fail;
using tangent::tools::finiteRange;

int main(int argc, char** argv) {
  CLI::App app{"Tangent: a safety layer for robot foundation models (perception -> constraints -> ATACOM)",
               "tangent"};
  app.set_version_flag("--version", std::string("tangent ") + TANGENT_VERSION);
  app.require_subcommand(1);

  // validate
  std::vector<std::string> files;
  bool verbose = false;
  auto* validate = app.add_subcommand(
      "validate",
      "Check scene, constraint-set, sphere-cover, robot-config and camera files against the file "
      "formats. Prints `ok`, or one line per problem as FILE:LINE:COLUMN: key.path: what is wrong. "
      "Exit 0 only when every file is valid.");
  validate->add_option("FILE", files, "files to check (a scene folder means its scene.yaml)")
      ->required();
  validate->add_flag("-v,--verbose", verbose, "also print the detected format of each valid file");
  validate->callback([&] {
    bool all_ok = true;
    for (const auto& f : files) {
      std::string kind;
      const auto problems = tangent::tools::validateFile(f, &kind);
      for (const auto& p : problems) std::cout << p.str() << '\n';
      if (!problems.empty()) all_ok = false;
      if (problems.empty() && verbose) std::cout << f << ": " << kind << '\n';
    }
    if (all_ok) std::cout << "ok\n";
    throw CLI::RuntimeError(all_ok ? 0 : 1);
  });

  // robot info | fk
  auto* robot = app.add_subcommand("robot", "Inspect a robot model (a robot config YAML or a URDF)");
  robot->require_subcommand(1);
  std::string robot_path, spheres_path, q_text, base_link, tip_link;
  std::vector<std::string> package_specs;
  bool json = false;
  auto common = [&](CLI::App* sub) {
    sub->add_option("ROBOT", robot_path, "robot config (tangent/robot YAML) or URDF")->required();
    sub->add_option("--package", package_specs, "package:// root as NAME=PATH (repeatable)");
    sub->add_option("--spheres", spheres_path, "sphere cover to use instead of the config's");
    sub->add_option("--base-link", base_link, "first link of the chain (default: config, or the URDF root)");
    sub->add_option("--tip-link", tip_link, "last link of the chain (default: config, or the only leaf)");
  };
  auto load = [&]() {
    std::map<std::string, std::string> packages;
    for (const auto& spec : package_specs) {
      std::string why;
      if (!tangent::tools::parsePackage(spec, &packages, &why)) fail(why);
    }
    auto loaded = tangent::tools::loadRobot(robot_path, packages, spheres_path, base_link, tip_link);
    if (!loaded) {
      for (const auto& d : loaded.errors()) std::cerr << "tangent: error: " << d.str() << '\n';
      throw CLI::RuntimeError(1);
    }
    return std::move(loaded).value();
  };
  auto* info = robot->add_subcommand("info", "Joints, limits, links, geometry and sphere counts");
  common(info);
  info->callback([&] { tangent::tools::printInfo(load(), std::cout); });
  auto* fk = robot->add_subcommand("fk", "Link poses and sphere centres in the base frame at a configuration");
  common(fk);
  fk->add_option("--q", q_text, "joint positions \"q1,...,qn\" (rad or m)")->required();
  fk->add_flag("--json", json, "machine-readable output");
  fk->callback([&] {
    const auto r = load();
    std::string why;
    const auto q = tangent::tools::parseJointList(q_text, &why);
    if (!q) fail(why);
    why = r.model.checkConfiguration(*q);
    if (!why.empty()) fail("--q: " + why);
    tangent::tools::printFk(r, *q, json, std::cout);
  });

  auto* simplify = robot->add_subcommand(
      "simplify", "Write one closed capsule mesh (OBJ, link frame) per link, enclosing its collision mesh");
  std::string simplify_dir;
  common(simplify);
  simplify->add_option("-o,--output", simplify_dir, "folder for <link>.obj")->required();
  simplify->callback([&] {
    const auto r = load();
    auto written = tangent::tools::simplifyRobot(r.model, simplify_dir, std::cout);
    if (!written) fail(written.errors().front().str());
  });

  // filter replay
  auto* filter = app.add_subcommand("filter", "The ATACOM safety filter");
  filter->require_subcommand(1);
  auto* replay = filter->add_subcommand("replay", "Run the filter over a CSV of policy actions, integrating q <- q + dq dt");
  tangent::tools::ReplayOptions replay_options;
  replay->add_option("--robot", replay_options.robot, "robot config with a sphere cover")->required();
  replay->add_option("--constraints", replay_options.constraints, "constraint set YAML")->required();
  replay->add_option("--config", replay_options.config, "filter config (tangent/filter YAML); default: built-in");
  replay->add_option("--q0", replay_options.q0, "initial joint positions \"q1,...,qn\"")->required();
  replay->add_option("--actions", replay_options.actions, "CSV: t,a_0..a_{n-1} (rad/s) or t,vx,vy (m/s)")->required();
  replay->add_option("--rate", replay_options.rate_hz, "control rate (Hz); default: the config's")->check(finiteRange(1.0, 20000.0));
  replay->add_option("--policy-rate", replay_options.policy_rate_hz, "space the CSV rows at this rate instead of their t")
      ->check(finiteRange(0.1, 20000.0));
  replay->add_option("--chunk", replay_options.chunk, "actions per policy chunk (rows k*M .. k*M+N-1 issued at row k*M)")
      ->check(CLI::Range(1, 1000));
  replay->add_option("--execute", replay_options.execute, "actions of each chunk executed before the next (default: all)")
      ->check(CLI::Range(1, 1000));
  replay->add_option("--interpolate", replay_options.interpolate, "between policy actions: zoh (default) or linear")
      ->check(CLI::IsMember({"zoh", "linear"}));
  replay->add_flag("--unsafe", replay_options.unsafe, "run the same actions without the filter, for comparison");
  replay->add_option("-o,--output", replay_options.output, "output CSV")->required();
  replay->callback([&] {
    const int rc = tangent::tools::replay(replay_options, std::cout, std::cerr);
    if (rc) throw CLI::RuntimeError(rc);
  });

  // spheres
  auto* spheres = app.add_subcommand("spheres", "Sphere cover of the robot's link meshes (collision, else visual)");
  std::string spheres_robot, spheres_out, view_path;
  std::vector<std::string> spheres_links, spheres_packages;
  tangent::constraints::SphereFitOptions fit_options;
  spheres->add_option("ROBOT", spheres_robot, "robot config (tangent/robot YAML) or URDF")->required();
  std::string check_path;
  auto* out_opt = spheres->add_option("-o,--output", spheres_out, "sphere cover YAML to write");
  auto* check_opt = spheres->add_option(
      "--check", check_path,
      "instead of fitting, score an existing cover: our YAML, or a URDF with <collision><sphere> elements");
  out_opt->excludes(check_opt);
  spheres->add_option("--links", spheres_links, "links to cover (default: every link with geometry)")->delimiter(',');
  spheres->add_option("--max-spheres-per-link", fit_options.max_spheres_per_link, "upper bound per link")
      ->check(CLI::Range(1, 64))->capture_default_str();
  spheres->add_option("--max-spheres", fit_options.max_spheres_total, "upper bound for the whole robot")
      ->check(CLI::Range(1, 4096))->capture_default_str();
  spheres->add_option("--tolerance", fit_options.tolerance_m, "coverage tolerance of the check (m)")
      ->check(finiteRange(0.0, 0.1))->capture_default_str();
  spheres->add_option("--max-edge", fit_options.max_edge_m, "mesh subdivision edge (m)")
      ->check(finiteRange(1e-4, 0.1))->capture_default_str();
  spheres->add_option("--package", spheres_packages, "package:// root as NAME=PATH (repeatable)");
  spheres->add_option("--tip-link", tip_link, "last link of the chain, for a URDF that branches");
  spheres->add_option("--view", view_path, "also write a picture of meshes and spheres, .glb or .ply (mid-range pose)");
  spheres->callback([&] {
    // refuse a bad picture name before minutes of work, not after
    if (!view_path.empty() && !tangent::tools::isViewFile(view_path))
      fail("--view " + view_path + ": the picture must be a .ply or .glb file");
    std::map<std::string, std::string> packages;
    for (const auto& spec : spheres_packages) {
      std::string why;
      if (!tangent::tools::parsePackage(spec, &packages, &why)) fail(why);
    }
    auto loaded = tangent::tools::loadRobot(spheres_robot, packages, "", "", tip_link, /*use_config_spheres=*/false);
    if (!loaded) fail(loaded.errors().front().str());
    const auto& model = loaded->model;
    if (!check_path.empty()) {
      const bool urdf = check_path.size() > 5 && check_path.substr(check_path.size() - 5) == ".urdf";
      auto cover = urdf ? tangent::constraints::coverFromUrdfSpheres(check_path)
                        : tangent::constraints::readSphereCover(check_path);
      if (!cover) fail(cover.errors().front().str());
      auto scored = tangent::constraints::scoreCover(model, *cover, fit_options);
      if (!scored) fail(scored.errors().front().str());
      tangent::tools::printCoverTable(*scored, fit_options.tolerance_m, std::cout);
      return;
    }
    if (spheres_out.empty()) fail("give -o FILE (or --check COVER)");
    fit_options.links = spheres_links;
    std::optional<tangent::tools::Progress> progress;  // the link count is known once fitting starts
    fit_options.progress = [&progress](int done, int total, const std::string& link) {
      if (!progress) progress.emplace(total);
      progress->step(done, "fitted " + link);
    };
    auto fit = tangent::constraints::fitRobot(model, fit_options);
    progress.reset();
    if (!fit) fail(fit.errors().front().str());
    for (const auto& w : fit->warnings) std::cerr << "warning: " << w << '\n';
    tangent::tools::printCoverTable(fit->stats, fit_options.tolerance_m, std::cout);
    if (auto errors = tangent::constraints::saveSphereCover(fit->cover, spheres_out); !errors.empty())
      fail(errors.front().str());
    std::cout << "wrote " << spheres_out << '\n';
    if (!view_path.empty()) {
      Eigen::VectorXd q(model.dof());
      for (int i = 0; i < model.dof(); ++i) {
        const auto& l = model.limits()[static_cast<std::size_t>(i)];
        q[i] = std::isfinite(l.lower + l.upper) ? (l.lower + l.upper) / 2 : 0.0;
      }
      if (auto errors = tangent::tools::writeCoverView(view_path, model, fit->cover, q); !errors.empty())
        fail(errors.front().str());
      std::cout << "wrote " << view_path << '\n';
    }
  });

  // subcommands that live in their own files (scene, render, calib, ...) register here
  tangent::tools::addRegisteredCommands(app);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "tangent: error: " << e.what() << '\n';
    return 1;
  }
  return 0;
}
