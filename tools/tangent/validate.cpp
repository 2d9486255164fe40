#include "validate.hpp"

#include <iostream>
#include <memory>

#include "cli_common.hpp"

#include <filesystem>

#include "tangent/calib/board.hpp"
#include "tangent/calib/camera_io.hpp"
#include "tangent/calib/handeye.hpp"
#include "tangent/calib/poses.hpp"
#include "tangent/constraints.hpp"
#include "tangent/constraints/filter_config.hpp"
#include "tangent/core/yaml_reader.hpp"
#include "tangent/perception/scene_description.hpp"
#include "tangent/render/render.hpp"

namespace tangent::tools {
namespace {

namespace fs = std::filesystem;

void checkExists(const std::string& file, const std::string& key, const std::string& what,
                 const std::string& resolved, bool directory, Diagnostics* out) {
  std::error_code ec;
  const bool ok = directory ? fs::is_directory(resolved, ec) : fs::is_regular_file(resolved, ec);
  if (!ok)
    out->push_back({file, 0, 0, key, what + " not found: " + resolved});
}

// line of a top-level key, for cross-file checks reported after parsing
int lineOf(const std::string& text, const std::string& key) {
  int line = 1;
  std::size_t pos = 0;
  while (pos < text.size()) {
    if (text.compare(pos, key.size() + 1, key + ":") == 0) return line;
    pos = text.find('\n', pos);
    if (pos == std::string::npos) break;
    ++pos;
    ++line;
  }
  return 0;
}

}  // namespace

Diagnostics validateFile(const std::string& path_in, std::string* kind) {
  std::string path = path_in;
  std::error_code ec;
  if (fs::is_directory(path, ec)) path = (fs::path(path) / "scene.yaml").string();
  Diagnostics errors;
  auto text = detail::readTextFile(path, &errors);
  if (!text) return errors;

  // find the format with the shared reader so syntax errors are reported the same way
  std::string format;
  bool intrinsics_like = false;
  {
    Diagnostics probe_errors;
    detail::YamlReader probe(path, &probe_errors);
    auto root = probe.parse(*text);
    if (!root) return probe_errors;
    const YAML::Node& doc = root->node;
    const YAML::Node f = doc["format"];
    if (f.IsDefined() && f.IsScalar()) format = f.Scalar();
    intrinsics_like = !f.IsDefined() && doc["camera_matrix"].IsDefined();
    if (format.empty() && !intrinsics_like) {
      return {{path, 1, 1, "format",
               "missing or not a string (expected one of tangent/scene, tangent/constraints, "
               "tangent/spheres, tangent/robot, tangent/filter, tangent/camera)"}};
    }
  }
  *kind = intrinsics_like ? "intrinsics" : format;

  if (format == constraints::kConstraintSetFormat) {
    auto r = constraints::parseConstraintSet(*text, path);
    if (!r) return r.errors();
  } else if (format == constraints::kSphereCoverFormat) {
    auto r = constraints::parseSphereCover(*text, path);
    if (!r) return r.errors();
  } else if (format == constraints::kRobotConfigFormat) {
    auto r = constraints::parseRobotConfig(*text, path);
    if (!r) return r.errors();
    Diagnostics missing;
    checkExists(path, "urdf", "URDF", r->resolve(r->urdf), false, &missing);
    if (!r->spheres.empty())
      checkExists(path, "spheres", "sphere cover", r->resolve(r->spheres), false, &missing);
    for (const auto& [name, root] : r->packages)
      checkExists(path, "packages." + name, "package root", r->resolve(root), true, &missing);
    for (auto& d : missing) {
      d.line = lineOf(*text, d.key.substr(0, d.key.find('.')));
      d.column = d.line ? 1 : 0;
    }
    return missing;
  } else if (format == constraints::kFilterFormat) {
    auto r = constraints::parseFilterFile(*text, path);
    if (!r) return r.errors();
  } else if (format == perception::kSceneFormat) {
    auto r = perception::parseSceneDescription(*text, path);
    if (!r) return r.errors();
  } else if (format == render::kRenderFormat) {
    auto r = render::parseRenderSpec(*text, path);
    if (!r) return r.errors();
  } else if (format == render::kTruthFormat) {
    auto r = render::parseGroundTruth(*text, path);
    if (!r) return r.errors();
  } else if (format == "tangent/board") {
    auto r = calib::parseBoardSpec(*text, path);
    if (!r) return r.errors();
  } else if (format == "tangent/poses") {
    auto r = calib::parsePoses(*text, path);
    if (!r) return r.errors();
  } else if (format == "tangent/handeye") {
    auto r = calib::parseHandEye(*text, path);
    if (!r) return r.errors();
  } else if (format == "tangent/camera" || intrinsics_like) {
    auto r = calib::parseIntrinsics(*text, path);
    if (!r) return r.errors();
  } else {
    return {{path, lineOf(*text, "format"), 1, "format",
             "unknown format '" + format +
                 "' (expected one of tangent/scene, tangent/constraints, tangent/spheres, "
                 "tangent/robot, tangent/filter, tangent/camera, tangent/board, tangent/poses, tangent/handeye, tangent/render, "
                 "tangent/render-truth)"}};
  }
  return {};
}


// ---- the `validate` command

namespace {

void addValidateCommand(CLI::App& app) {
  struct Args {
    std::vector<std::string> files;
    bool verbose = false;
  };
  auto a = std::make_shared<Args>();
  auto* validate = app.add_subcommand(
      "validate",
      "Check scene, constraint-set, sphere-cover, robot-config and camera files against the file "
      "formats. Prints `ok`, or one line per problem as FILE:LINE:COLUMN: key.path: what is wrong. "
      "Exit 0 only when every file is valid.");
  validate->add_option("FILE", a->files, "files to check (a scene folder means its scene.yaml)")
      ->required();
  validate->add_flag("-v,--verbose", a->verbose, "also print the detected format of each valid file");
  validate->callback([a] {
    bool all_ok = true;
    for (const auto& f : a->files) {
      std::string kind;
      const auto problems = validateFile(f, &kind);
      for (const auto& p : problems) std::cout << p.str() << '\n';
      if (!problems.empty()) all_ok = false;
      if (problems.empty() && a->verbose) std::cout << f << ": " << kind << '\n';
    }
    if (all_ok) std::cout << "ok\n";
    throw CLI::RuntimeError(all_ok ? 0 : 1);
  });

}

[[maybe_unused]] const bool registered = registerCommand("validate", addValidateCommand);

}  // namespace

}  // namespace tangent::tools
