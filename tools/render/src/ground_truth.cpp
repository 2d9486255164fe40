#include <filesystem>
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

}  // namespace

const RenderObject* GroundTruth::findObject(long long id) const {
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
                             const std::map<long long, std::string>& mesh_files) {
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
  return out.str();
}

Result<GroundTruth> parseGroundTruth(const std::string& text, const std::string& filename) {
  Diagnostics errors;
  YamlReader r(filename, &errors);
  auto root = r.parse(text);
  if (!root) return errors;
  r.header(*root, kTruthFormat, kTruthVersion);
  detail::checkKeys(r, *root, {"format", "version", "frame", "spec", "seed", "table", "cameras", "objects"});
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
