#include "tangent/perception/scene_description.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include "tangent/calib/camera_io.hpp"
#include "tangent/core/yaml_reader.hpp"
#include "tangent/core/yaml_writer.hpp"
#include "detail/scene_yaml.hpp"

namespace tangent::perception {
namespace {

namespace fs = std::filesystem;
using detail::YamlNode;
using detail::YamlReader;

std::optional<SceneCamera> readCamera(YamlReader& r, const YamlNode& n, const std::string& root_dir) {
  if (!r.expectMap(n)) return std::nullopt;
  const std::size_t before = r.errorCount();
  SceneCamera cam;
  if (auto v = r.string(r.required(n, "name"))) cam.model.name = *v;
  const YamlNode K = r.optional(n, "K");
  const YamlNode file = r.optional(n, "intrinsics");
  const YamlNode width = r.optional(n, "width"), height = r.optional(n, "height");
  if (K.present() && file.present()) {
    r.error(file, "give either K (inline) or intrinsics (a file), not both");
  } else if (file.present()) {
    if (auto path = r.string(file)) {
      cam.intrinsics_file = *path;
      const fs::path full = fs::path(*path).is_absolute() ? fs::path(*path) : fs::path(root_dir) / *path;
      const auto loaded = calib::readIntrinsics(full.lexically_normal().string());
      if (!loaded) {
        for (const Diagnostic& err : loaded.errors()) r.error(file, "cannot use intrinsics file: " + err.str());
      } else {
        const std::string name = cam.model.name;
        cam.model = *loaded;
        cam.model.name = name;
        cam.model.T_base_camera.setIdentity();
        // sizes given beside a file must agree with it
        for (const auto& [node, value] : {std::pair{width, cam.model.width}, {height, cam.model.height}}) {
          if (!node.present()) continue;
          if (auto v = r.integer(node); v && *v != value)
            r.error(node, "is " + std::to_string(*v) + " but the intrinsics file says " +
                              std::to_string(value));
        }
      }
    }
  } else if (!K.present()) {
    r.error(K, "missing required key (or give intrinsics: FILE)");
  } else {
    if (auto k = r.numbers(K, 9)) {
      cam.model.K << (*k)[0], (*k)[1], (*k)[2], (*k)[3], (*k)[4], (*k)[5], (*k)[6], (*k)[7], (*k)[8];
      if (!((*k)[0] > 0) || !((*k)[4] > 0)) {
        r.error(K, "focal lengths fx (K[0]) and fy (K[4]) must be > 0");
      } else if ((*k)[3] != 0 || (*k)[6] != 0 || (*k)[7] != 0 || (*k)[8] != 1) {
        r.error(K, "must be [fx, s, cx, 0, fy, cy, 0, 0, 1] (row-major)");
      }
    }
    for (const auto& [node, out] : {std::pair{r.required(n, "width"), &cam.model.width},
                                    {r.required(n, "height"), &cam.model.height}}) {
      if (auto v = r.integer(node)) {
        if (*v < 1 || *v > 100000) {
          r.error(node, "must be between 1 and 100000, got " + std::to_string(*v));
        } else {
          *out = static_cast<int>(*v);
        }
      }
    }
    if (auto d = r.optional(n, "distortion"); d.present()) readCameraDistortion(r, d, &cam.model);
  }
  if (auto v = r.positive(r.required(n, "depth_scale"))) cam.depth_scale_m = *v;
  if (auto T = r.transform(r.required(n, "T_base_camera"))) cam.model.T_base_camera = *T;
  if (r.errorCount() != before) return std::nullopt;
  return cam;
}

std::optional<SceneObject> readObject(YamlReader& r, const YamlNode& n) {
  if (!r.expectMap(n)) return std::nullopt;
  const std::size_t before = r.errorCount();
  SceneObject o;
  readSceneObjectKeys(r, n, &o);
  if (r.errorCount() != before) return std::nullopt;
  return o;
}

}  // namespace

const char* toString(ObjectRole role) {
  switch (role) {
    case ObjectRole::kTarget: return "target";
    case ObjectRole::kIgnore: return "ignore";
    default: return "obstacle";
  }
}

const SceneObject* SceneDescription::findObject(long long id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

ObjectRole SceneDescription::role(long long id) const {
  const SceneObject* o = findObject(id);
  return o ? o->role : ObjectRole::kObstacle;
}

Result<SceneDescription> parseSceneDescription(const std::string& text, const std::string& filename) {
  Diagnostics errors;
  YamlReader r(filename, &errors);
  auto root = r.parse(text);
  if (!root) return errors;
  r.header(*root, kSceneFormat, kSceneVersion);

  SceneDescription scene;
  scene.root_dir = fs::path(filename).parent_path().string();
  if (auto v = r.string(r.required(*root, "frame"))) scene.frame = *v;

  const YamlNode cameras = r.required(*root, "cameras");
  std::set<std::string> names;
  for (const auto& item : r.items(cameras)) {
    if (auto cam = readCamera(r, item, scene.root_dir)) {
      if (!names.insert(cam->model.name).second)
        r.error(r.optional(item, "name"), "duplicate camera name '" + cam->model.name + "'");
      scene.cameras.push_back(*cam);
    }
  }
  if (cameras.present() && cameras.node.IsSequence() && cameras.node.size() == 0)
    r.error(cameras, "needs at least one camera");

  const YamlNode frames = r.required(*root, "frames");
  if (auto v = r.strings(frames)) {
    if (v->empty()) r.error(frames, "needs at least one frame");
    std::set<std::string> seen;
    for (const auto& f : *v) {
      if (!seen.insert(f).second) r.error(frames, "duplicate frame '" + f + "'");
      if (f.find('/') != std::string::npos || f == "." || f == "..")
        r.error(frames, "frame name '" + f + "' must be a plain file name");
    }
    scene.frames = *v;
  }

  if (auto stamps = r.optional(*root, "timestamps"); stamps.present()) {
    if (auto v = r.string(stamps)) {
      const fs::path relative(*v);
      if (relative.is_absolute() || std::any_of(relative.begin(), relative.end(), [](const fs::path& part) {
            return part == "..";
          }))
        r.error(stamps, "'" + *v + "' must be a path inside the scene folder");
      else if (errors.empty()) {  // the rows name cameras and frames: only once they were read
        scene.timestamps_file = *v;
        const std::string path = (fs::path(scene.root_dir) / *v).string();
        auto stamps_s = detail::parseFile(path, [&](const std::string& t, const std::string& f) {
          return parseTimestamps(t, f, scene);
        });
        if (stamps_s) scene.stamps_s = std::move(stamps_s).value();
        else errors.insert(errors.end(), stamps_s.errors().begin(), stamps_s.errors().end());
      }
    }
  }

  if (auto objects = r.optional(*root, "objects"); objects.present()) {
    std::set<long long> ids;
    for (const auto& item : r.items(objects)) {
      if (auto o = readObject(r, item)) {
        if (!ids.insert(o->id).second)
          r.error(r.optional(item, "id"), "duplicate object id " + std::to_string(o->id));
        scene.objects.push_back(*o);
      }
    }
  }
  if (!errors.empty()) return errors;
  return scene;
}

Result<SceneDescription> readSceneDescription(const std::string& path) {
  std::string file = path;
  std::error_code ec;
  if (fs::is_directory(path, ec)) file = (fs::path(path) / "scene.yaml").string();
  return detail::parseFile(file, parseSceneDescription);
}

std::string writeSceneDescription(const SceneDescription& scene) {
  using namespace detail;
  YamlOut out;
  out.field("format", kSceneFormat).field("version", std::to_string(kSceneVersion));
  out.field("frame", yamlString(scene.frame));
  out.open("cameras");
  for (const auto& cam : scene.cameras) {
    const auto& m = cam.model;
    out.item().field("name", yamlString(m.name));
    out.field("width", std::to_string(m.width)).field("height", std::to_string(m.height));
    if (!cam.intrinsics_file.empty()) {
      out.field("intrinsics", yamlString(cam.intrinsics_file));
    } else {
      out.field("K", yamlList({m.K(0, 0), m.K(0, 1), m.K(0, 2), m.K(1, 0), m.K(1, 1), m.K(1, 2),
                               m.K(2, 0), m.K(2, 1), m.K(2, 2)}));
      if (const std::string d = cameraDistortionYaml(m); !d.empty()) out.field("distortion", d);
    }
    out.field("depth_scale", yamlNumber(cam.depth_scale_m));
    out.field("T_base_camera", yamlMatrix(m.T_base_camera.matrix()));
    out.close();
  }
  out.close();
  out.field("frames", yamlList(scene.frames));
  if (!scene.timestamps_file.empty()) out.field("timestamps", yamlString(scene.timestamps_file));
  if (!scene.objects.empty()) {
    out.open("objects");
    for (const auto& o : scene.objects) {
      out.element("{id: " + std::to_string(o.id) + ", name: " + yamlString(o.name) +
                  ", role: " + toString(o.role) + ", margin: " + yamlNumber(o.margin_m) + "}");
    }
    out.close();
  }
  return out.str();
}

Diagnostics saveSceneDescription(const SceneDescription& scene, const std::string& path) {
  if (!scene.stamps_s.empty() && !scene.timestamps_file.empty()) {
    Diagnostics d = detail::writeTextFileAtomic(
        (fs::path(path).parent_path() / scene.timestamps_file).string(), writeTimestamps(scene));
    if (!d.empty()) return d;
  }
  return detail::writeTextFileAtomic(path, writeSceneDescription(scene));
}

// frame,camera,stamp_s rows: every frame and camera of the scene exactly once, in any order;
// '#' lines and blank lines are comments
Result<std::vector<std::vector<double>>> parseTimestamps(const std::string& text, const std::string& filename,
                                                         const SceneDescription& scene) {
  Diagnostics errors;
  const auto error = [&](int line, int column, const char* key, const std::string& what) {
    errors.push_back({filename, line, column, key, what});
  };
  std::map<std::string, std::size_t> frame_of, camera_of;
  for (std::size_t f = 0; f < scene.frames.size(); ++f) frame_of[scene.frames[f]] = f;
  for (std::size_t c = 0; c < scene.cameras.size(); ++c) camera_of[scene.cameras[c].model.name] = c;
  const double unset = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::vector<double>> stamps(scene.frames.size(), std::vector<double>(scene.cameras.size(), unset));
  std::vector<std::vector<int>> line_of(scene.frames.size(), std::vector<int>(scene.cameras.size(), 0));
  std::istringstream in(text);
  std::string row;
  int line = 0;
  bool header = false;
  while (std::getline(in, row)) {
    ++line;
    if (!row.empty() && row.back() == '\r') row.pop_back();
    if (row.find_first_not_of(" \t") == std::string::npos || row[row.find_first_not_of(" \t")] == '#') continue;
    // the fields and the column (1-based) each starts at
    std::vector<std::pair<std::string, int>> fields;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = row.find(',', start);
      std::string field = row.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
      const std::size_t a = field.find_first_not_of(" \t"), b = field.find_last_not_of(" \t");
      fields.push_back({a == std::string::npos ? "" : field.substr(a, b - a + 1), static_cast<int>(start) + 1});
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    if (!header) {
      header = true;
      if (fields.size() != 3 || fields[0].first != "frame" || fields[1].first != "camera" || fields[2].first != "stamp_s")
        error(line, 1, "", "the first row must be the header frame,camera,stamp_s");
      continue;
    }
    if (fields.size() != 3) {
      error(line, 1, "", "expected 3 fields (frame,camera,stamp_s), got " + std::to_string(fields.size()));
      continue;
    }
    const auto frame = frame_of.find(fields[0].first);
    const auto camera = camera_of.find(fields[1].first);
    if (frame == frame_of.end()) error(line, fields[0].second, "frame", "'" + fields[0].first + "' is not in the scene's frames");
    if (camera == camera_of.end())
      error(line, fields[1].second, "camera", "'" + fields[1].first + "' is not one of the scene's cameras");
    double stamp = unset;
    const std::string& number = fields[2].first;
    char* end = nullptr;
    if (!number.empty()) stamp = std::strtod(number.c_str(), &end);
    if (number.empty() || end != number.c_str() + number.size() || !std::isfinite(stamp)) {
      error(line, fields[2].second, "stamp_s", "'" + number + "' is not a finite number of seconds");
      continue;
    }
    if (frame == frame_of.end() || camera == camera_of.end()) continue;
    int& seen = line_of[frame->second][camera->second];
    if (seen != 0) {
      error(line, 1, "", "frame " + fields[0].first + ", camera " + fields[1].first + " again (first on line " +
                             std::to_string(seen) + ")");
      continue;
    }
    seen = line;
    stamps[frame->second][camera->second] = stamp;
  }
  if (!header) error(1, 1, "", "empty: the header frame,camera,stamp_s and a row per frame and camera are required");
  if (!errors.empty()) return errors;
  for (std::size_t c = 0; c < scene.cameras.size(); ++c)
    for (std::size_t f = 0; f < scene.frames.size(); ++f) {
      if (line_of[f][c] == 0) {
        error(0, 0, "", "no row for frame " + scene.frames[f] + ", camera " + scene.cameras[c].model.name);
      } else if (f > 0 && line_of[f - 1][c] != 0 && !(stamps[f][c] > stamps[f - 1][c])) {
        error(line_of[f][c], 1, "stamp_s", "camera " + scene.cameras[c].model.name + ": frame " + scene.frames[f] +
                                               " is not after frame " + scene.frames[f - 1] + " (stamps must increase over frames)");
      }
    }
  if (!errors.empty()) return errors;
  return stamps;
}

std::string writeTimestamps(const SceneDescription& scene) {
  std::string out = "# capture times in seconds, per frame and camera (written by tangent)\nframe,camera,stamp_s\n";
  for (std::size_t f = 0; f < scene.stamps_s.size() && f < scene.frames.size(); ++f)
    for (std::size_t c = 0; c < scene.stamps_s[f].size() && c < scene.cameras.size(); ++c)
      out += scene.frames[f] + "," + scene.cameras[c].model.name + "," + detail::yamlNumber(scene.stamps_s[f][c]) + "\n";
  return out;
}

}  // namespace tangent::perception
