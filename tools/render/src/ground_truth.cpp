#include <filesystem>
#include <optional>
#include <set>

#include "spec_io.hpp"
#include "tangent/core/yaml_writer.hpp"
#include "tangent/render/render.hpp"

namespace tangent::render {
namespace {

namespace fs = std::filesystem;
using namespace tangent::detail;

std::string colourText(const std::array<std::uint8_t, 3>& c) {
  return "[" + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " + std::to_string(c[2]) + "]";
}

// the flow map the spec reader reads back (every key of the material, defaults included)
std::string materialText(const MaterialModel& m) {
  std::string out = std::string("{type: ") + toString(m.type);
  switch (m.type) {
    case Material::kTransparent:
      out += ", rim: {cos_max: " + yamlNumber(m.rim_cos_max) + ", probability: " + yamlNumber(m.rim_probability) +
             "}, tint: " + yamlNumber(m.tint);
      break;
    case Material::kDark: out += ", returns: " + yamlNumber(m.dark_returns); break;
    case Material::kSpecular:
      out += ", share: " + yamlNumber(m.specular_share) + ", behind: " +
             yamlList({m.specular_behind_min_m, m.specular_behind_max_m});
      break;
    default: break;
  }
  return out + "}";
}

std::string pixelsText(const RenderSpec& spec, const std::vector<std::map<long long, long long>>& per_camera,
                       long long id) {
  std::string pixels = "{";
  for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
    long long count = 0;
    if (c < per_camera.size())
      if (const auto it = per_camera[c].find(id); it != per_camera[c].end()) count = it->second;
    pixels += (c ? ", " : "") + yamlString(spec.cameras[c].model.name) + ": " + std::to_string(count);
  }
  return pixels + "}";
}

// a moving scene's `frames:` list: every frame's time and every object's state, box and pixels
void writeFrames(YamlOut& out, const RenderSpec& spec, const FrameVisiblePixels& visible) {
  out.comment("per frame (t = frame index / frame_rate s): true poses, velocities (base frame), boxes and pixels");
  out.open("frames");
  // a box changes only when its object moves (a mesh's box is a search, so worth keeping)
  std::vector<TrueBox> boxes_at_start;
  for (const auto& o : spec.objects) boxes_at_start.push_back(o.trueBox());
  for (std::size_t f = 0; f < spec.frames.size(); ++f) {
    const double t_s = spec.frameTime(f);
    const std::vector<ObjectState> states = spec.statesAt(t_s);
    out.item().field("name", yamlString(spec.frames[f])).field("t", yamlNumber(t_s));
    out.open("objects");
    for (std::size_t i = 0; i < spec.objects.size(); ++i) {
      RenderObject placed = spec.objects[i];
      placed.T_base_object = states[i].T_base_object;
      const bool still = placed.T_base_object.matrix() == spec.objects[i].T_base_object.matrix();
      const TrueBox box = still ? boxes_at_start[i] : placed.trueBox();
      out.item().field("id", std::to_string(placed.id));
      out.field("T_base_object", yamlMatrix(placed.T_base_object.matrix()));
      out.field("velocity", yamlVector(states[i].velocity_mps));
      out.field("angular_velocity", yamlVector(states[i].angular_velocity_radps));
      out.open("box");
      out.field("center", yamlVector(box.center_m));
      out.field("rotation", yamlMatrix(box.R_base_box));
      out.field("size", yamlVector(box.size_m));
      out.close();
      out.field("visible_pixels", pixelsText(spec, f < visible.size() ? visible[f] : std::vector<std::map<long long, long long>>{},
                                             placed.id));
      out.close();
    }
    out.close();
    out.close();
  }
  out.close();
}

// one object of a frame of the `frames:` list
std::optional<TruthObjectState> readFrameObject(YamlReader& r, const YamlNode& n, const GroundTruth& truth) {
  if (!r.expectMap(n)) return std::nullopt;
  const std::size_t before = r.errorCount();
  detail::checkKeys(r, n, {"id", "T_base_object", "velocity", "angular_velocity", "box", "visible_pixels"});
  TruthObjectState o;
  const YamlNode id = r.required(n, "id");
  if (auto v = r.integer(id)) {
    o.id = *v;
    if (!truth.findObject(o.id)) r.error(id, "no object with id " + std::to_string(o.id) + " in objects");
  }
  if (auto v = r.transform(r.required(n, "T_base_object"))) o.state.T_base_object = *v;
  if (auto v = r.vector3(r.required(n, "velocity"))) o.state.velocity_mps = *v;
  if (auto v = r.vector3(r.required(n, "angular_velocity"))) o.state.angular_velocity_radps = *v;
  const YamlNode box = r.required(n, "box");
  if (box.node.IsDefined() && r.expectMap(box)) {
    detail::checkKeys(r, box, {"center", "rotation", "size"});
    if (auto v = r.vector3(r.required(box, "center"))) o.box.center_m = *v;
    if (auto v = r.rotation(r.required(box, "rotation"))) o.box.R_base_box = *v;
    if (auto v = r.vector3(r.required(box, "size"))) o.box.size_m = *v;
  }
  const YamlNode pixels = r.required(n, "visible_pixels");
  if (pixels.node.IsDefined() && r.expectMap(pixels)) {
    for (const auto& kv : pixels.node) {
      const std::string camera = kv.first.Scalar();
      auto count = r.integer({kv.second, childPath(pixels.path, camera), pixels.node.Mark()});
      if (!truth.findCamera(camera)) {
        r.errorAt(kv.first.Mark(), childPath(pixels.path, camera), "no camera named '" + camera + "'");
      } else if (count) {
        o.visible_pixels[camera] = *count;
      }
    }
  }
  if (r.errorCount() != before) return std::nullopt;
  return o;
}

}  // namespace

const RenderObject* GroundTruth::findObject(long long id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

const TruthObjectState* TruthFrame::findObject(long long id) const {
  for (const auto& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

const TruthCamera* GroundTruth::findCamera(const std::string& name) const {
  for (const auto& c : cameras)
    if (c.name == name) return &c;
  return nullptr;
}

std::string writeGroundTruth(const RenderSpec& spec, const std::vector<CleanView>& views,
                             const std::map<long long, std::string>& mesh_files, const FrameVisiblePixels& visible) {
  YamlOut out;
  out.field("format", kTruthFormat).field("version", std::to_string(kTruthVersion));
  out.comment("the true scene behind scene.yaml: true extrinsics, shapes, poses and boxes (base frame, metres)");
  out.field("frame", "base");
  out.field("spec", yamlString(fs::path(spec.file).filename().string()));
  out.field("seed", std::to_string(spec.seed));
  const Table& t = spec.table;
  out.open("table");
  out.field("height", yamlNumber(t.height_m));
  out.field("center", yamlList({t.center_m.x(), t.center_m.y()}));
  out.field("size", yamlList({t.size_m.x(), t.size_m.y()}));
  out.field("thickness", yamlNumber(t.thickness_m));
  out.close();
  out.open("cameras");
  for (const auto& cam : spec.cameras) {
    out.item().field("name", yamlString(cam.model.name));
    out.field("T_base_camera", yamlMatrix(cam.model.T_base_camera.matrix()));
    out.field("T_base_camera_written", yamlMatrix(cam.T_base_camera_written.matrix()));
    const Eigen::Isometry3d error = cam.model.T_base_camera.inverse() * cam.T_base_camera_written;
    out.field("extrinsic_error", "{translation_m: " + yamlNumber(error.translation().norm()) + ", rotation_rad: " +
                                     yamlNumber(Eigen::AngleAxisd(error.linear()).angle()) + "}");
    out.close();
  }
  out.close();
  out.open("objects");
  for (const auto& o : spec.objects) {
    out.item().field("id", std::to_string(o.id)).field("name", yamlString(o.name));
    out.field("role", perception::toString(o.role)).field("margin", yamlNumber(o.margin_m));
    out.field("shape", toString(o.shape));
    switch (o.shape) {
      case Shape::kBox: out.field("size", yamlVector(o.size_m)); break;
      case Shape::kCylinder: out.field("radius", yamlNumber(o.radius_m)).field("height", yamlNumber(o.height_m)); break;
      case Shape::kSphere: out.field("radius", yamlNumber(o.radius_m)); break;
      case Shape::kMesh: {
        const auto it = mesh_files.find(o.id);
        out.field("mesh", yamlString(it != mesh_files.end() ? it->second : o.mesh_file));
        out.field("scale", yamlNumber(it != mesh_files.end() ? 1.0 : o.mesh_scale));
        break;
      }
    }
    out.field("colour", colourText(o.colour_rgb));
    // opaque (the default) is left out, so renders made before materials existed stay byte-identical
    if (o.material.type != Material::kOpaque) out.field("material", materialText(o.material));
    out.field("T_base_object", yamlMatrix(o.T_base_object.matrix()));
    const TrueBox box = o.trueBox();
    out.open("box");
    out.field("center", yamlVector(box.center_m));
    out.field("rotation", yamlMatrix(box.R_base_box));
    out.field("size", yamlVector(box.size_m));
    out.close();
    out.field("surface_area", yamlNumber(o.surfaceArea()));
    std::string pixels = "{";
    for (std::size_t c = 0; c < spec.cameras.size() && c < views.size(); ++c) {
      const auto it = views[c].visible_pixels.find(o.id);
      pixels += (c ? ", " : "") + yamlString(spec.cameras[c].model.name) + ": " +
                std::to_string(it != views[c].visible_pixels.end() ? it->second : 0);
    }
    out.field("visible_pixels", pixels + "}");
    out.close();
  }
  out.close();
  if (spec.moving()) writeFrames(out, spec, visible);
  return out.str();
}

Result<GroundTruth> parseGroundTruth(const std::string& text, const std::string& filename) {
  Diagnostics errors;
  YamlReader r(filename, &errors);
  auto root = r.parse(text);
  if (!root) return errors;
  r.header(*root, kTruthFormat, kTruthVersion);
  detail::checkKeys(r, *root, {"format", "version", "frame", "spec", "seed", "table", "cameras", "objects", "frames"});
  GroundTruth truth;
  truth.file = filename;
  const std::string base_dir = fs::path(filename).parent_path().string();
  if (auto f = r.string(r.required(*root, "frame")); f && *f != "base")
    r.error(r.optional(*root, "frame"), "expected frame 'base', got '" + *f + "'");
  detail::readTable(r, r.required(*root, "table"), &truth.table);
  std::set<std::string> names;
  for (const auto& item : r.items(r.required(*root, "cameras"))) {
    if (!r.expectMap(item)) continue;
    detail::checkKeys(r, item, {"name", "T_base_camera", "T_base_camera_written", "extrinsic_error"});
    TruthCamera cam;
    if (auto v = r.string(r.required(item, "name"))) cam.name = *v;
    if (!names.insert(cam.name).second) r.error(item, "duplicate camera name '" + cam.name + "'");
    if (auto v = r.transform(r.required(item, "T_base_camera"))) cam.T_base_camera = *v;
    if (auto v = r.transform(r.required(item, "T_base_camera_written"))) cam.T_base_camera_written = *v;
    truth.cameras.push_back(cam);
  }
  std::set<long long> ids;
  for (const auto& item : r.items(r.required(*root, "objects"))) {
    auto o = detail::readObject(r, item, nullptr, base_dir, truth.objects.size(),
                                {"box", "surface_area", "visible_pixels"});
    if (!o) continue;
    if (!ids.insert(o->id).second) r.error(item, "duplicate object id " + std::to_string(o->id));
    // the pixel counts belong to the cameras
    const YamlNode pixels = r.optional(item, "visible_pixels");
    if (pixels.node.IsDefined() && r.expectMap(pixels)) {
      for (const auto& kv : pixels.node) {
        const std::string camera = kv.first.Scalar();
        auto count = r.integer({kv.second, childPath(pixels.path, camera), pixels.node.Mark()});
        auto it = std::find_if(truth.cameras.begin(), truth.cameras.end(),
                               [&](const TruthCamera& c) { return c.name == camera; });
        if (it == truth.cameras.end()) {
          r.errorAt(kv.first.Mark(), childPath(pixels.path, camera), "no camera named '" + camera + "'");
        } else if (count) {
          it->visible_pixels[o->id] = *count;
        }
      }
    }
    truth.objects.push_back(*o);
  }
  // a moving scene's frames (optional: static scenes and every file written before motion have none)
  if (auto frames = r.optional(*root, "frames"); frames.node.IsDefined()) {
    std::set<std::string> frame_names;
    for (const auto& item : r.items(frames)) {
      if (!r.expectMap(item)) continue;
      detail::checkKeys(r, item, {"name", "t", "objects"});
      TruthFrame frame;
      const YamlNode name = r.required(item, "name");
      if (auto v = r.string(name)) {
        frame.name = *v;
        if (!frame_names.insert(frame.name).second) r.error(name, "duplicate frame '" + frame.name + "'");
      }
      const YamlNode t = r.required(item, "t");
      if (auto v = r.nonNegative(t)) {
        frame.t_s = *v;
        if (!truth.frames.empty() && !(frame.t_s > truth.frames.back().t_s))
          r.error(t, "must be after the previous frame's t: " + yamlNumber(truth.frames.back().t_s));
      }
      std::set<long long> frame_ids;
      for (const auto& object : r.items(r.required(item, "objects"))) {
        auto o = readFrameObject(r, object, truth);
        if (!o) continue;
        if (!frame_ids.insert(o->id).second)
          r.error(r.optional(object, "id"), "duplicate object id " + std::to_string(o->id));
        frame.objects.push_back(*o);
      }
      truth.frames.push_back(frame);
    }
  }
  if (!errors.empty()) return errors;
  return truth;
}

Result<GroundTruth> readGroundTruth(const std::string& path) {
  std::string file = path;
  std::error_code ec;
  if (fs::is_directory(path, ec)) file = (fs::path(path) / "ground_truth.yaml").string();
  return tangent::detail::parseFile(file, parseGroundTruth);
}

}  // namespace tangent::render
