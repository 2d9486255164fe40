// tangent scene SCENE -o constraints.yaml [--report DIR]: the offline perception run.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli_common.hpp"
#include "tangent/constraints/constraint_set.hpp"
#include "tangent/perception/bop.hpp"
#include "tangent/perception/pipeline.hpp"
#include "tangent/perception/report.hpp"
#include "tangent/perception/scene_description.hpp"
#include "view.hpp"

namespace tangent::tools {
namespace {

struct SceneArgs {
  std::string scene_path, out_path, report_dir, html_path, bop_images, box_method = "min-volume", workspace, table;
  bool no_completion = false, no_consistency = false, no_silhouettes = false, quiet = false;
  perception::PipelineOptions options;
};

// "a,b,c" -> numbers; empty optional and *why set on a bad list
std::optional<std::vector<double>> parseNumbers(const std::string& text, std::size_t count, const std::string& flag,
                                                std::string* why) {
  std::vector<double> values;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double v = std::strtod(item.c_str(), &end);
    if (item.empty() || *end != '\0' || !std::isfinite(v)) {
      *why = flag + ": '" + item + "' is not a finite number";
      return std::nullopt;
    }
    values.push_back(v);
  }
  if (values.size() != count) {
    *why = flag + ": expected " + std::to_string(count) + " comma-separated numbers, got " + std::to_string(values.size());
    return std::nullopt;
  }
  return values;
}

std::string utcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

void runScene(SceneArgs& a) {
  namespace fs = std::filesystem;
  std::string why;
  if (a.box_method == "min-volume") {
    a.options.box_method = perception::BoxMethod::kMinVolume;
  } else if (a.box_method == "gravity") {
    a.options.box_method = perception::BoxMethod::kGravityAligned;
  } else if (a.box_method == "pca") {
    a.options.box_method = perception::BoxMethod::kPca;
  } else {
    fail("--box-method: '" + a.box_method + "' is not one of min-volume, gravity, pca");
  }
  a.options.support_completion = !a.no_completion;
  a.options.multiview_consistency = !a.no_consistency;
  a.options.silhouette_cover = !a.no_silhouettes;
  if (a.options.depth_min_m >= a.options.depth_max_m) fail("--depth-min must be below --depth-max");
  if (!a.workspace.empty()) {
    const auto v = parseNumbers(a.workspace, 6, "--workspace", &why);
    if (!v) fail(why);
    constraints::Workspace w;
    w.min_m = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
    w.max_m = Eigen::Vector3d((*v)[3], (*v)[4], (*v)[5]);
    if ((w.min_m.array() >= w.max_m.array()).any()) fail("--workspace: min must be below max on every axis");
    a.options.workspace = w;
  }
  if (!a.table.empty()) {
    const auto v = parseNumbers(a.table, 4, "--table", &why);
    if (!v) fail(why);
    constraints::Plane p;
    p.name = "table";
    p.normal = Eigen::Vector3d((*v)[0], (*v)[1], (*v)[2]);
    if (p.normal.norm() < 1e-9) fail("--table: the normal is zero");
    p.offset_m = (*v)[3] / p.normal.norm();
    p.normal.normalize();
    a.options.table = p;
  }

  // the scene: a tangent scene folder (or its scene.yaml), or a BOP scene
  const bool bop = fs::is_directory(a.scene_path) && fs::exists(fs::path(a.scene_path) / "scene_camera.json");
  std::optional<perception::SceneDescription> scene;
  if (bop) {
    std::vector<int> ids;
    std::stringstream ss(a.bop_images);
    std::string item;
    while (std::getline(ss, item, ',')) {
      char* end = nullptr;
      const long v = std::strtol(item.c_str(), &end, 10);
      if (item.empty() || *end != '\0' || v < 0) fail("--bop-images: '" + item + "' is not an image id");
      ids.push_back(static_cast<int>(v));
    }
    if (ids.empty()) fail("--bop-images: a BOP scene needs the image ids to fuse, e.g. --bop-images 0,3,17");
    auto read = perception::readBopScene(a.scene_path, ids);
    if (!read) fail(read.errors().front().str());
    scene = std::move(read).value();
  } else {
    if (!a.bop_images.empty()) fail("--bop-images: " + a.scene_path + " is not a BOP scene (no scene_camera.json)");
    auto read = perception::readSceneDescription(a.scene_path);
    if (!read) fail(read.errors().front().str());
    scene = std::move(read).value();
  }
  a.options.source_scene = a.scene_path;

  // load every view, with a progress line
  const bool tty = stderrIsTty() && !a.quiet;
  auto progress = [&](std::size_t done, std::size_t total, const std::string& what) {
    if (a.quiet || total < 2) return;
    if (tty) {
      const int width = 30;
      const int filled = static_cast<int>(width * done / total);
      std::cerr << "\rloading [" << std::string(static_cast<std::size_t>(filled), '#')
                << std::string(static_cast<std::size_t>(width - filled), ' ') << "] " << done << "/" << total << " "
                << what << "        " << std::flush;
      if (done == total) std::cerr << '\n';
    } else if (done < total) {
      std::cerr << "loading " << done + 1 << "/" << total << " " << what << '\n';
    }
  };
  const auto t0 = std::chrono::steady_clock::now();
  auto views = perception::loadViews(*scene, progress);
  if (!views) fail(views.errors().front().str());
  const auto t1 = std::chrono::steady_clock::now();
  auto result = perception::runScenePipeline(*scene, *views, a.options);
  if (!result) fail(result.errors().front().str());
  const auto t2 = std::chrono::steady_clock::now();

  constraints::ConstraintSet set = result->constraints;
  set.created = utcNow();
  set.source_tool = std::string("tangent ") + TANGENT_VERSION;
  if (auto errors = constraints::saveConstraintSet(set, a.out_path); !errors.empty()) fail(errors.front().str());

  for (const auto& w : result->warnings) std::cerr << "warning: " << w << '\n';
  if (!a.quiet) {
    std::cout << perception::summaryTable(*result);
    const auto& t = result->times;
    const double load_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
    const double run_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
    std::printf(
        "%zu views, %zu boxes; load %.0f ms, pipeline %.1f ms (lift %.1f, consistency %.1f, plane %.1f, fuse %.1f, "
        "clean %.1f, boxes %.1f: hull %.1f, silhouettes %.1f)\n",
        views->size(), result->fits.size(), load_ms, run_ms, t.lift_ms, t.consistency_ms, t.plane_ms, t.fuse_ms,
        t.clean_ms, t.boxes_ms, t.hull_ms, t.silhouette_ms);
    std::cout << "wrote " << a.out_path << '\n';
  }
  if (!a.html_path.empty()) {
    auto html = view::scenePage(*scene, *result);
    if (!html) fail(html.errors().front().str());
    if (auto e = view::savePage(*html, a.html_path); !e.empty()) fail(e.front().str());
    if (!a.quiet) std::cout << "wrote " << a.html_path << '\n';
  }
  if (!a.report_dir.empty()) {
    auto files = perception::writeReport(a.report_dir, *scene, *views, *result);
    if (!files) fail(files.errors().front().str());
    if (!a.quiet)
      std::cout << "wrote report " << a.report_dir << " (" << files->overlays.size() << " overlays, "
                << files->cloud_ply << ", " << files->summary << ")\n";
  }
}

void addSceneCommand(CLI::App& app) {
  auto args = std::make_shared<SceneArgs>();
  auto* cmd = app.add_subcommand(
      "scene",
      "Scene -> constraint set: lift the masked depth of every camera into the base frame, fuse each object, "
      "clean it, find the table, fit minimum-volume boxes and write the constraints YAML (constraints/README.md#constraint-set). "
      "SCENE is a scene folder (scene.yaml) or a BOP scene folder.");
  cmd->add_option("SCENE", args->scene_path, "scene folder, its scene.yaml, or a BOP scene folder")->required();
  cmd->add_option("-o,--output", args->out_path, "constraint set to write (YAML)")->required();
  cmd->add_option("--html", args->html_path, "also write a 3D page of the clouds, boxes, table and cameras (tangent view)");
  cmd->add_option("--report", args->report_dir, "also write overlays (PNG), scene.ply and summary.txt here");
  cmd->add_option("--bop-images", args->bop_images, "BOP: comma-separated image ids to fuse");
  cmd->add_option("--box-method", args->box_method, "min-volume | gravity (rotation about the table normal only) | pca")
      ->capture_default_str();
  cmd->add_flag("--no-completion", args->no_completion, "do not extend boxes of objects standing on the table down to it");
  cmd->add_option("--clearance", args->options.clearance_m, "the constraint set's margin (m) kept from every box")
      ->check(finiteRange(0.0, 1.0))->capture_default_str();
  cmd->add_option("--voxel", args->options.voxel_m, "voxel size (m) for each object's cloud; 0 = off")
      ->check(finiteRange(0.0, 0.1))->capture_default_str();
  cmd->add_option("--erode", args->options.erode_px, "mask erosion (pixels)")->check(CLI::Range(0, 50))->capture_default_str();
  cmd->add_option("--object-stride", args->options.object_stride_px,
                  "lift every n-th object pixel in u and v (tangent live uses 2)")->check(CLI::Range(1, 8))->capture_default_str();
  cmd->add_option("--min-points", args->options.min_points, "objects with fewer fused points are skipped")
      ->capture_default_str();
  cmd->add_option("--depth-min", args->options.depth_min_m, "nearest depth used (m)")->check(finiteRange(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--depth-max", args->options.depth_max_m, "farthest depth used (m)")->check(finiteRange(0.0, 100.0))
      ->capture_default_str();
  cmd->add_flag("--no-consistency", args->no_consistency,
                "keep points another camera contradicts (sees free space through them, or another surface there)");
  cmd->add_option("--consistency-px", args->options.consistency_mask_px,
                  "mask tolerance (pixels) of the multi-view consistency test")
      ->check(CLI::Range(0, 50))->capture_default_str();
  cmd->add_option("--min-depth-share", args->options.min_depth_share,
                  "objects with a smaller share of mask pixels with valid, consistent depth get the visual hull of their "
                  "masks instead of a box around their points")
      ->check(finiteRange(0.0, 1.0))->capture_default_str();
  cmd->add_flag("--no-silhouettes", args->no_silhouettes, "do not grow boxes until they cover the objects' masks");
  cmd->add_option("--workspace", args->workspace, "workspace box as xmin,ymin,zmin,xmax,ymax,zmax (m)");
  cmd->add_option("--table", args->table, "table plane nx,ny,nz,offset instead of detecting it");
  cmd->add_option("--threads", args->options.threads,
                  "worker threads (0: one per core); the result is the same for any count, so a robot computer can keep "
                  "cores free for its control loop")
      ->check(CLI::Range(0, 256))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "print only warnings and errors");
  cmd->callback([args] { runScene(*args); });
}

[[maybe_unused]] const bool registered = registerCommand("scene", addSceneCommand);

}  // namespace
}  // namespace tangent::tools
