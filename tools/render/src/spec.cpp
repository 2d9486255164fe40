#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "random.hpp"
#include "spec_io.hpp"
#include "tangent/constraints/mesh.hpp"
#include "tangent/core/yaml_writer.hpp"
#include "detail/scene_yaml.hpp"  // perception/src: shared with scene.yaml
#include "tangent/render/render.hpp"

namespace tangent::render {
namespace detail {

namespace fs = std::filesystem;

void checkKeys(YamlReader& r, const YamlNode& n, const std::vector<const char*>& allowed) {
  if (!n.node.IsDefined() || !n.node.IsMap()) return;
  for (const auto& kv : n.node) {
    if (!kv.first.IsScalar()) continue;  // reported by expectMap
    const std::string key = kv.first.Scalar();
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      r.errorAt(kv.first.Mark(), tangent::detail::childPath(n.path, key), "unknown key (expected one of: " + list + ")");
    }
  }
}

std::optional<std::array<std::uint8_t, 3>> readColour(YamlReader& r, const YamlNode& n) {
  auto c = r.numbers(n, 3);
  if (!c) return std::nullopt;
  std::array<std::uint8_t, 3> out{};
  for (int i = 0; i < 3; ++i) {
    const double v = (*c)[static_cast<std::size_t>(i)];
    if (v < 0 || v > 255 || v != std::floor(v)) {
      r.error(n, "colour components must be integers 0..255");
      return std::nullopt;
    }
    out[static_cast<std::size_t>(i)] = static_cast<std::uint8_t>(v);
  }
  return out;
}

std::array<std::uint8_t, 3> defaultColour(std::size_t index) {
  // saturated, well separated hues that stay distinct from the brown table and grey floor
  static const std::array<std::array<std::uint8_t, 3>, 10> colours{{{210, 40, 40},
                                                                    {40, 110, 210},
                                                                    {50, 170, 70},
                                                                    {230, 180, 30},
                                                                    {150, 60, 190},
                                                                    {30, 180, 180},
                                                                    {240, 120, 30},
                                                                    {220, 90, 160},
                                                                    {120, 120, 40},
                                                                    {240, 240, 240}}};
  return colours[index % colours.size()];
}

bool readTable(YamlReader& r, const YamlNode& n, Table* table) {
  if (!r.expectMap(n)) return false;
  const std::size_t before = r.errorCount();
  checkKeys(r, n, {"height", "center", "size", "thickness", "colour", "checker"});
  if (auto v = r.number(r.required(n, "height"))) table->height_m = *v;
  if (auto v = r.numbers(r.required(n, "center"), 2)) table->center_m = {(*v)[0], (*v)[1]};
  const YamlNode size = r.required(n, "size");
  if (auto v = r.numbers(size, 2)) {
    if (!((*v)[0] > 0) || !((*v)[1] > 0)) {
      r.error(size, "table size must be > 0 along x and y");
    } else {
      table->size_m = {(*v)[0], (*v)[1]};
    }
  }
  if (auto t = r.optional(n, "thickness"); t.present())
    if (auto v = r.positive(t)) table->thickness_m = *v;
  if (auto c = r.optional(n, "colour"); c.present())
    if (auto v = readColour(r, c)) table->colour_rgb = *v;
  if (auto c = r.optional(n, "checker"); c.present())
    if (auto v = r.nonNegative(c)) table->checker_m = *v;
  return r.errorCount() == before;
}

bool readMaterial(YamlReader& r, const YamlNode& n, MaterialModel* material) {
  const std::size_t before = r.errorCount();
  // a name, or a map {type: NAME, ...the material's own keys}
  const bool is_map = n.node.IsMap();
  if (is_map && !r.expectMap(n)) return false;
  const YamlNode type = is_map ? r.required(n, "type") : n;
  MaterialModel m;
  auto s = r.string(type);
  if (!s) return false;
  std::vector<const char*> keys{"type"};
  if (*s == "opaque") {
    m.type = Material::kOpaque;
  } else if (*s == "transparent") {
    m.type = Material::kTransparent;
    keys.insert(keys.end(), {"rim", "tint"});
  } else if (*s == "dark") {
    m.type = Material::kDark;
    keys.push_back("returns");
  } else if (*s == "specular") {
    m.type = Material::kSpecular;
    keys.insert(keys.end(), {"share", "behind"});
  } else {
    r.error(type, "unknown material '" + *s + "' (expected opaque, transparent, dark or specular)");
    return false;
  }
  if (!is_map) {
    *material = m;
    return true;
  }
  checkKeys(r, n, keys);
  auto fraction = [&](const YamlNode& p, double* out) {
    if (!p.node.IsDefined()) return;
    if (auto v = r.nonNegative(p)) {
      if (*v > 1) {
        r.error(p, "must be in [0, 1]");
      } else {
        *out = *v;
      }
    }
  };
  if (m.type == Material::kTransparent) {
    if (auto rim = r.optional(n, "rim"); rim.node.IsDefined() && r.expectMap(rim)) {
      checkKeys(r, rim, {"cos_max", "probability"});
      fraction(r.optional(rim, "cos_max"), &m.rim_cos_max);
      fraction(r.optional(rim, "probability"), &m.rim_probability);
    }
    fraction(r.optional(n, "tint"), &m.tint);
  } else if (m.type == Material::kDark) {
    fraction(r.optional(n, "returns"), &m.dark_returns);
  } else if (m.type == Material::kSpecular) {
    fraction(r.optional(n, "share"), &m.specular_share);
    if (auto b = r.optional(n, "behind"); b.node.IsDefined()) {
      if (auto v = r.numbers(b, 2)) {
        if (!((*v)[0] > 0) || !((*v)[1] >= (*v)[0])) {
          r.error(b, "must be [min, max] with 0 < min <= max (metres behind the surface)");
        } else {
          m.specular_behind_min_m = (*v)[0];
          m.specular_behind_max_m = (*v)[1];
        }
      }
    }
  }
  if (r.errorCount() != before) return false;
  *material = m;
  return true;
}

// `pose` (standing on the table) or `T_base_object` of map `n`, for an object whose shape is
// read: an object's own keys, or one of its keyframes
bool readPlacement(YamlReader& r, const YamlNode& n, const Table* table, const RenderObject& o,
                   Eigen::Isometry3d* T_base_object) {
  const std::size_t before = r.errorCount();
  const YamlNode pose = r.optional(n, "pose");
  const YamlNode T = r.optional(n, "T_base_object");
  if (pose.node.IsDefined() && T.node.IsDefined()) {
    r.error(T, "give either pose (on the table) or T_base_object, not both");
  } else if (T.node.IsDefined()) {
    if (auto v = r.transform(T)) *T_base_object = *v;
  } else if (!table) {
    r.error(T, "missing required key");
  } else if (!pose.node.IsDefined()) {
    r.error(pose, "missing required key (or give T_base_object)");
  } else if (r.expectMap(pose)) {
    checkKeys(r, pose, {"x", "y", "yaw", "yaw_deg"});
    const auto x = r.number(r.required(pose, "x"));
    const auto y = r.number(r.required(pose, "y"));
    const YamlNode yaw = r.optional(pose, "yaw"), yaw_deg = r.optional(pose, "yaw_deg");
    double yaw_rad = 0;
    if (yaw.node.IsDefined() && yaw_deg.node.IsDefined()) {
      r.error(yaw_deg, "give either yaw (rad) or yaw_deg, not both");
    } else if (yaw.node.IsDefined()) {
      if (auto v = r.number(yaw)) yaw_rad = *v;
    } else if (yaw_deg.node.IsDefined()) {
      if (auto v = r.number(yaw_deg)) yaw_rad = *v * M_PI / 180;
    }
    if (x && y) {
      // yaw turns about the vertical, so the lowest point of the shape stays the same
      const double bottom = o.localBounds().min().z();
      RenderObject placed = o;
      placed.T_base_object = Eigen::Translation3d(*x, *y, table->height_m - bottom) *
                             Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ());
      // a point on the table, not hanging over its edge
      const TrueBox box = placed.trueBox();
      for (int corner = 0; corner < 8; ++corner) {
        const Eigen::Vector3d local((corner & 1 ? 0.5 : -0.5) * box.size_m.x(), (corner & 2 ? 0.5 : -0.5) * box.size_m.y(),
                                    0);
        const Eigen::Vector3d p = box.center_m + box.R_base_box * local;
        if (std::abs(p.x() - table->center_m.x()) > table->size_m.x() / 2 + 1e-9 ||
            std::abs(p.y() - table->center_m.y()) > table->size_m.y() / 2 + 1e-9) {
          r.error(pose, "object '" + o.name + "' stands partly off the table");
          break;
        }
      }
      *T_base_object = placed.T_base_object;
    }
  }
  return r.errorCount() == before;
}

std::optional<RenderObject> readObject(YamlReader& r, const YamlNode& n, const Table* table,
                                       const std::string& base_dir, std::size_t index,
                                       const std::vector<const char*>& extra_keys, bool placed_by_keyframes) {
  if (!r.expectMap(n)) return std::nullopt;
  const std::size_t before = r.errorCount();
  std::vector<const char*> keys{"id",   "name",  "role", "margin",        "shape", "size", "radius",
                                "height", "mesh", "scale", "T_base_object", "colour", "material"};
  if (table) keys.push_back("pose");
  keys.insert(keys.end(), extra_keys.begin(), extra_keys.end());
  checkKeys(r, n, keys);
  RenderObject o;
  o.colour_rgb = defaultColour(index);
  perception::SceneObject keys_of_scene;  // id, name, role, margin: read as scene.yaml reads them
  perception::readSceneObjectKeys(r, n, &keys_of_scene);
  o.id = keys_of_scene.id;
  o.name = keys_of_scene.name;
  o.role = keys_of_scene.role;
  o.margin_m = keys_of_scene.margin_m;
  if (auto c = r.optional(n, "colour"); c.present())
    if (auto v = readColour(r, c)) o.colour_rgb = *v;
  if (auto m = r.optional(n, "material"); m.present()) readMaterial(r, m, &o.material);

  // the shape and the keys it needs; keys of other shapes are mistakes
  const YamlNode shape = r.required(n, "shape");
  std::vector<const char*> needs, forbids;
  if (auto s = r.string(shape)) {
    if (*s == "box") {
      o.shape = Shape::kBox;
      const YamlNode size = r.required(n, "size");
      if (auto v = r.vector3(size)) {
        if (!(v->minCoeff() > 0)) {
          r.error(size, "box edges must be > 0");
        } else {
          o.size_m = *v;
        }
      }
      forbids = {"radius", "height", "mesh", "scale"};
    } else if (*s == "cylinder") {
      o.shape = Shape::kCylinder;
      if (auto v = r.positive(r.required(n, "radius"))) o.radius_m = *v;
      if (auto v = r.positive(r.required(n, "height"))) o.height_m = *v;
      forbids = {"size", "mesh", "scale"};
    } else if (*s == "sphere") {
      o.shape = Shape::kSphere;
      if (auto v = r.positive(r.required(n, "radius"))) o.radius_m = *v;
      forbids = {"size", "height", "mesh", "scale"};
    } else if (*s == "mesh") {
      o.shape = Shape::kMesh;
      const YamlNode file = r.required(n, "mesh");
      if (auto sc = r.optional(n, "scale"); sc.present())
        if (auto v = r.positive(sc)) o.mesh_scale = *v;
      if (auto path = r.string(file)) {
        o.mesh_file = *path;
        const fs::path full = fs::path(*path).is_absolute() ? fs::path(*path) : fs::path(base_dir) / *path;
        auto loaded = constraints::loadMesh(full.lexically_normal().string());
        if (!loaded) {
          r.error(file, "cannot load mesh: " + loaded.errors().front().str());
        } else if (loaded->triangles.empty()) {
          r.error(file, "mesh has no triangles");
        } else {
          constraints::TriangleMesh mesh = std::move(loaded).value();
          for (auto& v : mesh.vertices) v *= o.mesh_scale;
          o.mesh = std::make_shared<const MeshBvh>(std::move(mesh));
        }
      }
      forbids = {"size", "radius", "height"};
    } else {
      r.error(shape, "unknown shape '" + *s + "' (expected box, cylinder, sphere or mesh)");
    }
  }
  for (const char* key : forbids)
    if (auto extra = r.optional(n, key); extra.node.IsDefined())
      r.error(extra, std::string("not used by a ") + toString(o.shape) + " (remove it)");
  if (r.errorCount() != before) return std::nullopt;

  // the pose: full, or standing on the table; a keyframed motion gives it as its first keyframe
  if (placed_by_keyframes) {
    for (const char* key : {"pose", "T_base_object"})
      if (auto extra = r.optional(n, key); extra.node.IsDefined())
        r.error(extra, "the pose at t = 0 is the first keyframe's (motion.keyframes[0]); remove it here");
  } else {
    readPlacement(r, n, table, o, &o.T_base_object);
  }
  if (r.errorCount() != before) return std::nullopt;
  return o;
}

}  // namespace detail

namespace {

namespace fs = std::filesystem;
using detail::YamlNode;
using detail::YamlReader;

Eigen::Isometry3d lookAt(const Eigen::Vector3d& eye, const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  // OpenCV camera: z forward, x right, y down; so x = z x up and y = z x x
  const Eigen::Vector3d z = (target - eye).normalized();
  const Eigen::Vector3d x = z.cross(up).normalized();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear().col(0) = x;
  T.linear().col(1) = y;
  T.linear().col(2) = z;
  T.translation() = eye;
  return T;
}

std::optional<RenderCamera> readCamera(YamlReader& r, const YamlNode& n) {
  if (!r.expectMap(n)) return std::nullopt;
  const std::size_t before = r.errorCount();
  detail::checkKeys(r, n, {"name", "width", "height", "K", "distortion", "depth_scale", "T_base_camera", "look_at"});
  RenderCamera cam;
  const YamlNode name = r.required(n, "name");
  if (auto v = r.string(name)) {
    if (v->find('/') != std::string::npos || *v == "." || *v == "..") {
      r.error(name, "camera name '" + *v + "' must be a plain folder name");
    } else {
      cam.model.name = *v;
    }
  }
  for (const auto& [node, out] :
       {std::pair{r.required(n, "width"), &cam.model.width}, {r.required(n, "height"), &cam.model.height}}) {
    if (auto v = r.integer(node)) {
      if (*v < 1 || *v > 16384) {
        r.error(node, "must be between 1 and 16384, got " + std::to_string(*v));
      } else {
        *out = static_cast<int>(*v);
      }
    }
  }
  const YamlNode K = r.required(n, "K");
  if (auto k = r.numbers(K, 9)) {
    cam.model.K << (*k)[0], (*k)[1], (*k)[2], (*k)[3], (*k)[4], (*k)[5], (*k)[6], (*k)[7], (*k)[8];
    if (!((*k)[0] > 0) || !((*k)[4] > 0)) {
      r.error(K, "focal lengths fx (K[0]) and fy (K[4]) must be > 0");
    } else if ((*k)[3] != 0 || (*k)[6] != 0 || (*k)[7] != 0 || (*k)[8] != 1) {
      r.error(K, "must be [fx, s, cx, 0, fy, cy, 0, 0, 1] (row-major)");
    }
  }
  if (auto d = r.optional(n, "distortion"); d.present()) {
    detail::checkKeys(r, d, {"model", "coeffs"});
    perception::readCameraDistortion(r, d, &cam.model);
  }
  const YamlNode scale = r.required(n, "depth_scale");
  if (auto v = r.positive(scale)) cam.depth_scale_m = *v;
  const YamlNode T = r.optional(n, "T_base_camera");
  const YamlNode look = r.optional(n, "look_at");
  if (T.node.IsDefined() && look.node.IsDefined()) {
    r.error(look, "give either T_base_camera or look_at, not both");
  } else if (T.node.IsDefined()) {
    if (auto v = r.transform(T)) cam.model.T_base_camera = *v;
  } else if (!look.node.IsDefined()) {
    r.error(T, "missing required key (or give look_at: {eye, target, up})");
  } else if (r.expectMap(look)) {
    detail::checkKeys(r, look, {"eye", "target", "up"});
    const auto eye = r.vector3(r.required(look, "eye"));
    const auto target = r.vector3(r.required(look, "target"));
    Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
    if (auto u = r.optional(look, "up"); u.node.IsDefined())
      if (auto v = r.vector3(u)) up = *v;
    if (eye && target) {
      const Eigen::Vector3d forward = *target - *eye;
      if (!(forward.norm() > 1e-9)) {
        r.error(look, "eye and target must differ");
      } else if (!(forward.normalized().cross(up).norm() > 1e-6)) {
        r.error(look, "up must not be parallel to the viewing direction");
      } else {
        cam.model.T_base_camera = lookAt(*eye, *target, up);
      }
    }
  }
  if (r.errorCount() != before) return std::nullopt;
  if (const std::string why = cam.model.check(); !why.empty()) {
    r.error(n, why);
    return std::nullopt;
  }
  return cam;
}

void readNoise(YamlReader& r, const YamlNode& n, NoiseModel* noise) {
  if (!r.expectMap(n)) return;
  detail::checkKeys(r, n, {"depth_sigma", "dropout", "edges", "extrinsic_error", "depth_range"});
  auto probability = [&](const YamlNode& p, double* out) {
    if (!p.node.IsDefined()) return;
    if (auto v = r.nonNegative(p)) {
      if (*v > 1) {
        r.error(p, "is a probability: must be in [0, 1]");
      } else {
        *out = *v;
      }
    }
  };
  if (auto s = r.optional(n, "depth_sigma"); s.node.IsDefined() && r.expectMap(s)) {
    detail::checkKeys(r, s, {"a", "b"});
    if (auto v = r.nonNegative(r.required(s, "a"))) noise->sigma_a_m = *v;
    if (auto v = r.nonNegative(r.required(s, "b"))) noise->sigma_b_per_m = *v;
  }
  probability(r.optional(n, "dropout"), &noise->dropout);
  if (auto e = r.optional(n, "edges"); e.node.IsDefined() && r.expectMap(e)) {
    detail::checkKeys(r, e, {"threshold", "width_px", "flying_probability", "dropout"});
    if (auto t = r.optional(e, "threshold"); t.node.IsDefined())
      if (auto v = r.positive(t)) noise->edge_threshold_m = *v;
    if (auto w = r.optional(e, "width_px"); w.node.IsDefined()) {
      if (auto v = r.integer(w)) {
        if (*v < 0 || *v > 16) {
          r.error(w, "must be between 0 and 16 pixels, got " + std::to_string(*v));
        } else {
          noise->edge_width_px = static_cast<int>(*v);
        }
      }
    }
    probability(r.optional(e, "flying_probability"), &noise->flying_probability);
    probability(r.optional(e, "dropout"), &noise->edge_dropout);
  }
  if (auto x = r.optional(n, "extrinsic_error"); x.node.IsDefined() && r.expectMap(x)) {
    detail::checkKeys(r, x, {"translation_mm", "rotation_deg"});
    if (auto t = r.optional(x, "translation_mm"); t.node.IsDefined())
      if (auto v = r.nonNegative(t)) noise->extrinsic_translation_m = *v / 1000;
    if (auto a = r.optional(x, "rotation_deg"); a.node.IsDefined()) {
      if (auto v = r.nonNegative(a)) {
        if (*v > 10) {
          r.error(a, "an extrinsic error above 10 degrees is not 'slightly wrong'");
        } else {
          noise->extrinsic_rotation_rad = *v * M_PI / 180;
        }
      }
    }
  }
  if (auto d = r.optional(n, "depth_range"); d.node.IsDefined()) {
    if (auto v = r.numbers(d, 2)) {
      if (!((*v)[0] >= 0) || !((*v)[1] > (*v)[0])) {
        r.error(d, "must be [min, max] with 0 <= min < max (metres)");
      } else {
        noise->min_depth_m = (*v)[0];
        noise->max_depth_m = (*v)[1];
      }
    }
  }
}

// objects[].motion: constant velocity or keyframes (render.hpp: ObjectMotion); `o` is the object
// as read, its shape places the keyframes' poses on the table
bool readMotion(YamlReader& r, const YamlNode& n, const Table* table, double frame_rate_hz, const RenderObject& o,
                ObjectMotion* motion) {
  if (!r.expectMap(n)) return false;
  const std::size_t before = r.errorCount();
  detail::checkKeys(r, n, {"velocity", "angular_velocity", "keyframes"});
  if (!(frame_rate_hz > 0)) r.error(n, "a moving object needs frame_rate > 0 (frame f is at t = f / frame_rate)");
  const YamlNode velocity = r.optional(n, "velocity");
  const YamlNode angular = r.optional(n, "angular_velocity");
  const YamlNode keyframes = r.optional(n, "keyframes");
  ObjectMotion m;
  if (keyframes.node.IsDefined()) {
    if (velocity.node.IsDefined() || angular.node.IsDefined())
      r.error(keyframes, "give either velocity/angular_velocity (constant velocity) or keyframes, not both");
    const std::vector<YamlNode> items = r.items(keyframes);
    if (keyframes.node.IsSequence() && items.empty()) r.error(keyframes, "needs at least one keyframe (at t: 0)");
    for (std::size_t k = 0; k < items.size(); ++k) {
      const YamlNode& item = items[k];
      if (!r.expectMap(item)) continue;
      detail::checkKeys(r, item, table ? std::vector<const char*>{"t", "pose", "T_base_object"}
                                       : std::vector<const char*>{"t", "T_base_object"});
      Keyframe key;
      const YamlNode t = r.required(item, "t");
      if (auto v = r.number(t)) {
        if (k == 0 && *v != 0) {
          r.error(t, "the first keyframe must be at t: 0 (it is the object's pose at the start), got " +
                         tangent::detail::yamlNumber(*v));
        } else if (k > 0 && !m.keyframes.empty() && !(*v > m.keyframes.back().t_s)) {
          r.error(t, "must be after the previous keyframe's t: " + tangent::detail::yamlNumber(m.keyframes.back().t_s) +
                         " (strictly increasing)");
        }
        key.t_s = *v;
      }
      const bool placed = detail::readPlacement(r, item, table, o, &key.T_base_object);
      if (placed) m.keyframes.push_back(key);
    }
  } else if (!velocity.node.IsDefined() && !angular.node.IsDefined()) {
    r.error(n, "needs velocity, angular_velocity or keyframes");
  } else {
    if (velocity.node.IsDefined())
      if (auto v = r.vector3(velocity)) m.velocity_mps = *v;
    if (angular.node.IsDefined())
      if (auto v = r.vector3(angular)) m.angular_velocity_radps = *v;
  }
  if (r.errorCount() != before) return false;
  *motion = m;
  return true;
}

}  // namespace

Result<RenderSpec> parseRenderSpec(const std::string& text, const std::string& filename) {
  Diagnostics errors;
  YamlReader r(filename, &errors);
  auto root = r.parse(text);
  if (!root) return errors;
  r.header(*root, kRenderFormat, kRenderVersion);
  detail::checkKeys(r, *root,
                    {"format", "version", "seed", "frames", "frame_rate", "light", "table", "floor", "cameras", "objects",
                     "noise"});
  RenderSpec spec;
  spec.file = filename;
  const std::string base_dir = fs::path(filename).parent_path().string();

  if (auto s = r.optional(*root, "seed"); s.node.IsDefined()) {
    if (auto v = r.integer(s)) {
      if (*v < 0) {
        r.error(s, "must be >= 0");
      } else {
        spec.seed = static_cast<std::uint64_t>(*v);
      }
    }
  }
  if (auto f = r.optional(*root, "frames"); f.node.IsDefined()) {
    if (f.node.IsScalar()) {
      if (auto v = r.integer(f)) {
        if (*v < 1 || *v > 1000) {
          r.error(f, "frame count must be between 1 and 1000, got " + std::to_string(*v));
        } else {
          spec.frames.clear();
          for (long long i = 0; i < *v; ++i) {
            // zero-padded to six digits, like the frame names of recorded datasets
            std::string name = std::to_string(i);
            spec.frames.push_back(std::string(name.size() < 6 ? 6 - name.size() : 0, '0') + name);
          }
        }
      }
    } else if (auto v = r.strings(f)) {
      std::set<std::string> seen;
      if (v->empty()) r.error(f, "needs at least one frame");
      for (const auto& name : *v) {
        if (!seen.insert(name).second) r.error(f, "duplicate frame '" + name + "'");
        if (name.find('/') != std::string::npos || name == "." || name == "..")
          r.error(f, "frame name '" + name + "' must be a plain file name");
      }
      spec.frames = *v;
    }
  }
  if (auto f = r.optional(*root, "frame_rate"); f.node.IsDefined())
    if (auto v = r.positive(f)) spec.frame_rate_hz = *v;
  if (auto l = r.optional(*root, "light"); l.node.IsDefined()) {
    if (auto v = r.vector3(l)) {
      if (!(v->norm() > 0)) {
        r.error(l, "light direction must not be zero");
      } else {
        spec.light_direction_base = v->normalized();
      }
    }
  }
  const YamlNode table = r.required(*root, "table");
  const bool table_ok = table.node.IsDefined() && detail::readTable(r, table, &spec.table);
  if (auto f = r.optional(*root, "floor"); f.node.IsDefined() && r.expectMap(f)) {
    detail::checkKeys(r, f, {"height", "colour"});
    spec.floor.enabled = true;
    const YamlNode h = r.required(f, "height");
    if (auto v = r.number(h)) {
      if (table_ok && !(*v < spec.table.height_m - spec.table.thickness_m))
        r.error(h, "the floor must be below the table's underside");
      spec.floor.height_m = *v;
    }
    if (auto c = r.optional(f, "colour"); c.present())
      if (auto v = detail::readColour(r, c)) spec.floor.colour_rgb = *v;
  }

  const YamlNode cameras = r.required(*root, "cameras");
  std::set<std::string> camera_names;
  for (const auto& item : r.items(cameras)) {
    if (auto cam = readCamera(r, item)) {
      if (!camera_names.insert(cam->model.name).second)
        r.error(r.optional(item, "name"), "duplicate camera name '" + cam->model.name + "'");
      spec.cameras.push_back(*cam);
    }
  }
  if (cameras.present() && cameras.node.IsSequence() && cameras.node.size() == 0)
    r.error(cameras, "needs at least one camera");

  if (auto n = r.optional(*root, "noise"); n.node.IsDefined()) readNoise(r, n, &spec.noise);

  const YamlNode objects = r.required(*root, "objects");
  std::set<long long> ids;
  std::set<std::string> names;
  std::vector<YamlNode> object_nodes;
  std::map<long long, YamlNode> motion_nodes;  // by object id, where a moving object's errors point
  for (const auto& item : r.items(objects)) {
    // a keyframed object takes its pose at t = 0 from its first keyframe
    const YamlNode motion = item.node.IsMap() ? r.optional(item, "motion") : YamlNode{};
    const bool keyframed =
        motion.node.IsDefined() && motion.node.IsMap() && r.optional(motion, "keyframes").node.IsDefined();
    const Table* on_table = table_ok ? &spec.table : nullptr;
    auto o = detail::readObject(r, item, on_table, base_dir, spec.objects.size(), {"motion"}, keyframed);
    if (!o) continue;
    if (motion.node.IsDefined()) {
      ObjectMotion m;
      if (!readMotion(r, motion, on_table, spec.frame_rate_hz, *o, &m)) continue;
      if (keyframed) o->T_base_object = m.keyframes.front().T_base_object;
      spec.motions[o->id] = m;
      motion_nodes[o->id] = motion;
    }
    if (!ids.insert(o->id).second) r.error(r.optional(item, "id"), "duplicate object id " + std::to_string(o->id));
    if (!names.insert(o->name).second) r.error(r.optional(item, "name"), "duplicate object name '" + o->name + "'");
    // objects must not interpenetrate (their true boxes are compared: conservative for round shapes)
    const TrueBox box = o->trueBox();
    TrueBox shrunk = box;
    shrunk.size_m -= Eigen::Vector3d::Constant(1e-6);  // touching is allowed
    for (const auto& other : spec.objects) {
      if (boxesOverlap(shrunk, other.trueBox())) {
        r.error(item, "object '" + o->name + "' overlaps object '" + other.name + "' (their true boxes intersect)");
        break;
      }
    }
    spec.objects.push_back(*o);
    object_nodes.push_back(item);
  }
  // moving objects must not pass through others either: the same test at every frame's time, once
  // per pair (static pairs were checked above)
  if (spec.moving() && errors.empty()) {
    const std::size_t n = spec.objects.size();
    std::vector<TrueBox> boxes_at_start(n);
    for (std::size_t i = 0; i < n; ++i) boxes_at_start[i] = spec.objects[i].trueBox();
    std::set<std::pair<std::size_t, std::size_t>> reported;
    for (std::size_t f = 1; f < spec.frames.size(); ++f) {
      const double t_s = spec.frameTime(f);
      const std::vector<RenderObject> placed = spec.objectsAt(t_s);
      std::vector<TrueBox> boxes(n);
      for (std::size_t i = 0; i < n; ++i)
        boxes[i] = spec.motions.count(placed[i].id) ? placed[i].trueBox() : boxes_at_start[i];
      for (std::size_t i = 0; i < n; ++i) {
        if (!spec.motions.count(placed[i].id)) continue;
        TrueBox shrunk = boxes[i];
        shrunk.size_m -= Eigen::Vector3d::Constant(1e-6);
        for (std::size_t j = 0; j < n; ++j) {
          if (j == i || (spec.motions.count(placed[j].id) && j < i)) continue;  // a moving pair once
          if (reported.count({std::min(i, j), std::max(i, j)}) || !boxesOverlap(shrunk, boxes[j])) continue;
          reported.insert({std::min(i, j), std::max(i, j)});
          r.error(motion_nodes.at(placed[i].id), "object '" + placed[i].name + "' overlaps object '" + placed[j].name +
                                                     "' at t = " + tangent::detail::yamlNumber(t_s) + " s (frame " +
                                                     spec.frames[f] + ")");
        }
      }
    }
  }
  // the extrinsic errors are drawn once per camera from the spec's seed
  for (std::size_t i = 0; i < spec.cameras.size(); ++i)
    spec.cameras[i].T_base_camera_written =
        perturbExtrinsic(spec.cameras[i].model.T_base_camera, spec.noise, detail::mixSeed(spec.seed ^ (0xe7u + i)));
  if (!errors.empty()) return errors;
  return spec;
}

Result<RenderSpec> readRenderSpec(const std::string& path) {
  return tangent::detail::parseFile(path, parseRenderSpec);
}

}  // namespace tangent::render
