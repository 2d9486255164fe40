#include "validate.hpp"

#include <filesystem>

#include "tangent/calib/board.hpp"
#include "tangent/calib/camera_io.hpp"
#include "tangent/calib/handeye.hpp"
#include "tangent/calib/poses.hpp"
#include "tangent/constraints.hpp"
#include "tangent/constraints/filter_config.hpp"
#include "tangent/constraints/detail/yaml_reader.hpp"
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
  } else if (format == "tangent/board" || format == "tangent/poses" || format == "tangent/handeye") {
    const calib::FileError* e = nullptr;
    const auto board = format == "tangent/board" ? calib::parseBoardSpec(*text, path)
                                                 : std::variant<calib::BoardSpec, calib::FileError>(calib::BoardSpec{});
    const auto poses = format == "tangent/poses" ? calib::parsePoses(*text, path)
                                                 : std::variant<std::vector<calib::RobotPose>, calib::FileError>(
                                                       std::vector<calib::RobotPose>{});
    const auto handeye = format == "tangent/handeye"
                             ? calib::parseHandEye(*text, path)
                             : std::variant<calib::HandEyeCalibration, calib::FileError>(calib::HandEyeCalibration{});
    if (!e) e = std::get_if<calib::FileError>(&board);
    if (!e) e = std::get_if<calib::FileError>(&poses);
    if (!e) e = std::get_if<calib::FileError>(&handeye);
    if (e) return {{e->file, e->line, e->column, e->key, e->message}};
  } else if (format == "tangent/camera" || intrinsics_like) {
    const auto r = calib::parseIntrinsics(*text, path);
    if (const auto* e = std::get_if<calib::FileError>(&r))
      return {{e->file, e->line, e->column, e->key, e->message}};
  } else {
    return {{path, lineOf(*text, "format"), 1, "format",
             "unknown format '" + format +
                 "' (expected one of tangent/scene, tangent/constraints, tangent/spheres, "
                 "tangent/robot, tangent/filter, tangent/camera, tangent/board, tangent/poses, tangent/handeye, tangent/render, "
                 "tangent/render-truth)"}};
  }
  return {};
}

}  // namespace tangent::tools
