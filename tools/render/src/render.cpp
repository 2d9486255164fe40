#include "tangent/render/render.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>

#include "random.hpp"
#include "tangent/core/yaml_writer.hpp"

namespace tangent::render {
namespace {

namespace fs = std::filesystem;

// an object's base-frame bounding sphere: most rays miss most objects, and this test is cheap
struct Culled {
  const RenderObject* object;
  Eigen::Vector3d center_base;
  double radius_m;
};

// where the ray enters and leaves a sphere; false on a miss (d need not be unit)
bool sphereSpan(const Eigen::Vector3d& center, double radius, const Ray& ray, double* t_in, double* t_out) {
  const Eigen::Vector3d oc = ray.origin - center;
  const double a = ray.direction.squaredNorm(), b = oc.dot(ray.direction), c = oc.squaredNorm() - radius * radius;
  const double disc = b * b - a * c;
  if (disc < 0) return false;
  *t_in = (-b - std::sqrt(disc)) / a;
  *t_out = (-b + std::sqrt(disc)) / a;
  return true;
}

std::uint8_t shade(std::uint8_t c, double f) {
  return static_cast<std::uint8_t>(std::clamp(std::lround(c * f), 0l, 255l));
}

// One uniform draw in [0, 1) per (pixel, object, purpose): a hash, not a stream, so a pixel's
// draw does not depend on which other pixels or objects drew before it.
double pixelUniform(std::uint64_t seed, std::size_t pixel, long long object_id, unsigned purpose) {
  const std::uint64_t key = detail::mixSeed(seed ^ detail::mixSeed((static_cast<std::uint64_t>(pixel) << 2) | purpose)) +
                            static_cast<std::uint64_t>(object_id);
  return static_cast<double>(detail::mixSeed(key) >> 11) * 0x1.0p-53;
}

}  // namespace

TrueBox Table::box() const {
  TrueBox b;
  b.center_m = Eigen::Vector3d(center_m.x(), center_m.y(), height_m - thickness_m / 2);
  b.size_m = Eigen::Vector3d(size_m.x(), size_m.y(), thickness_m);
  return b;
}

const char* toString(MaskLayout layout) {
  switch (layout) {
    case MaskLayout::kBinary: return "binary";
    case MaskLayout::kSam2: return "sam2";
    default: return "palette";
  }
}

namespace {

// What a camera's pixels see that no object changes: the rays (an iterative undistortion each,
// for a distorted camera) and where they meet the table or the floor. Computed once per camera and
// shared by every frame of a moving scene. 33 bytes per pixel: a table hit's normal is a signed
// base axis, so a code stands for it.
struct CameraRays {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> directions;  // per pixel, with camera z = 1
  std::vector<double> background_t;         // per pixel: the table's hit, or else the floor's
  // 0 nothing; 1..3: the table, normal +x, +y, +z; -1..-3: -x, -y, -z; kFloor: the floor
  std::vector<std::int8_t> background;
  static constexpr std::int8_t kFloor = 4;

  // Tiles of kTile x kTile pixels, each with the cone that holds all its rays (unit axis, half
  // angle): an object's bounding sphere outside a tile's cone meets none of its rays, so the
  // per-pixel loop skips it there. Only ever skips what sphereSpan would reject, so the pixels are
  // the same as without tiles (render_test compares against a per-pixel loop over every object).
  static constexpr int kTile = 8;
  int tiles_x = 0, tiles_y = 0;
  std::vector<Eigen::Vector3d> tile_axis;
  std::vector<double> tile_half_angle;

  Ray ray(std::size_t i) const { return Ray{origin, directions[i]}; }
  std::optional<Hit> backgroundHit(std::size_t i) const {
    const std::int8_t code = background[i];
    if (code == 0) return std::nullopt;
    if (code == kFloor) return Hit{background_t[i], Eigen::Vector3d::UnitZ()};
    const Eigen::Vector3d axis = Eigen::Vector3d::Unit(std::abs(code) - 1);
    return Hit{background_t[i], code > 0 ? axis : Eigen::Vector3d(-axis)};
  }
};

CameraRays castRays(const RenderSpec& spec, std::size_t camera_index) {
  const calib::CameraModel& model = spec.cameras.at(camera_index).model;
  const std::size_t n = static_cast<std::size_t>(model.width) * model.height;
  CameraRays out;
  out.origin = model.T_base_camera.translation();
  out.directions.resize(n);
  out.background_t.assign(n, 0.0);
  out.background.assign(n, 0);
  const TrueBox table = spec.table.box();
  const Eigen::Matrix3d R_base_camera = model.T_base_camera.linear();
  for (int v = 0; v < model.height; ++v) {
    for (int u = 0; u < model.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * model.width + u;
      const Eigen::Vector2d xy = model.undistortNormalized(Eigen::Vector2d(u, v));
      // direction with camera z = 1: the hit parameter t is the depth along the optical axis
      const Ray ray{out.origin, R_base_camera * Eigen::Vector3d(xy.x(), xy.y(), 1.0)};
      out.directions[i] = ray.direction;
      const Ray table_ray{ray.origin - table.center_m, ray.direction};
      if (auto hit = intersectBox(table.size_m / 2, table_ray)) {
        int axis = 0;
        hit->normal.cwiseAbs().maxCoeff(&axis);
        out.background_t[i] = hit->t;
        out.background[i] = static_cast<std::int8_t>(hit->normal[axis] > 0 ? axis + 1 : -(axis + 1));
      } else if (spec.floor.enabled && ray.direction.z() < 0) {
        const double t = (spec.floor.height_m - ray.origin.z()) / ray.direction.z();
        if (t > 0) {
          out.background_t[i] = t;
          out.background[i] = CameraRays::kFloor;
        }
      }
    }
  }
  out.tiles_x = (model.width + CameraRays::kTile - 1) / CameraRays::kTile;
  out.tiles_y = (model.height + CameraRays::kTile - 1) / CameraRays::kTile;
  for (int ty = 0; ty < out.tiles_y; ++ty) {
    for (int tx = 0; tx < out.tiles_x; ++tx) {
      Eigen::Vector3d axis = Eigen::Vector3d::Zero();
      const int u1 = std::min(model.width, (tx + 1) * CameraRays::kTile), v1 = std::min(model.height, (ty + 1) * CameraRays::kTile);
      for (int v = ty * CameraRays::kTile; v < v1; ++v)
        for (int u = tx * CameraRays::kTile; u < u1; ++u) axis += out.directions[static_cast<std::size_t>(v) * model.width + u].normalized();
      axis.normalize();
      double half = 0;
      for (int v = ty * CameraRays::kTile; v < v1; ++v)
        for (int u = tx * CameraRays::kTile; u < u1; ++u) {
          const Eigen::Vector3d d = out.directions[static_cast<std::size_t>(v) * model.width + u].normalized();
          half = std::max(half, std::atan2(axis.cross(d).norm(), axis.dot(d)));
        }
      out.tile_axis.push_back(axis);
      out.tile_half_angle.push_back(half);
    }
  }
  return out;
}

// whether a sphere can meet any ray of a tile (false only when it certainly cannot)
bool sphereInCone(const Eigen::Vector3d& origin, const Eigen::Vector3d& axis, double half_angle, const Culled& c) {
  const Eigen::Vector3d w = c.center_base - origin;
  const double dist = w.norm();
  if (dist <= c.radius_m * (1 + 1e-9) + 1e-12) return true;  // the camera inside the sphere
  const double angular_radius = std::asin(std::min(1.0, c.radius_m / dist));
  const double angle = std::atan2(axis.cross(w).norm(), axis.dot(w));
  return angle <= half_angle + angular_radius + 1e-6;  // slack far above the rounding of these angles
}

// one camera's clean render of `objects` (posed for one frame) against the cached background
CleanView renderObjects(const RenderSpec& spec, std::size_t camera_index, const std::vector<RenderObject>& objects,
                        const CameraRays& rays) {
  const calib::CameraModel& model = spec.cameras.at(camera_index).model;
  CleanView view;
  view.width = model.width;
  view.height = model.height;
  const std::size_t n = static_cast<std::size_t>(view.width) * view.height;
  view.depth_m.assign(n, 0.0);
  view.ids.assign(n, 0);
  view.rgb.assign(3 * n, 0);
  for (const auto& o : objects) view.visible_pixels[o.id] = 0;

  std::vector<Culled> culled;
  for (const auto& o : objects) {
    const Eigen::AlignedBox3d local = o.localBounds();
    culled.push_back({&o, o.T_base_object * local.center(), 0.5 * local.sizes().norm() + 1e-9});
  }
  const Eigen::Vector3d light = spec.light_direction_base.normalized();
  const std::array<std::uint8_t, 3> background{25, 25, 30};

  const std::uint64_t material_seed = materialSeed(spec.seed, camera_index);
  struct Glass {
    Hit hit;
    const RenderObject* object;
  };
  std::vector<Glass> glass;  // the transparent objects a ray meets in front of the first other surface

  std::vector<const Culled*> candidates;
  for (int tile = 0; tile < rays.tiles_x * rays.tiles_y; ++tile) {
    const int tx = tile % rays.tiles_x, ty = tile / rays.tiles_x;
    candidates.clear();
    for (const auto& c : culled)  // in the objects' order, so that ties resolve as they always did
      if (sphereInCone(rays.origin, rays.tile_axis[static_cast<std::size_t>(tile)],
                       rays.tile_half_angle[static_cast<std::size_t>(tile)], c))
        candidates.push_back(&c);
    const int u1 = std::min(view.width, (tx + 1) * CameraRays::kTile), v1 = std::min(view.height, (ty + 1) * CameraRays::kTile);
    for (int v = ty * CameraRays::kTile; v < v1; ++v) {
      for (int u = tx * CameraRays::kTile; u < u1; ++u) {
        const std::size_t i = static_cast<std::size_t>(v) * view.width + u;
        const Ray ray = rays.ray(i);
        // the nearest surface that is not glass: an object, the table or the floor
        std::optional<Hit> best;
        const RenderObject* hit_object = nullptr;
        int surface = 0;  // 0 nothing, 1 object, 2 table, 3 floor
        glass.clear();
        for (const Culled* c : candidates) {
          double t_in, t_out;
          if (!sphereSpan(c->center_base, c->radius_m, ray, &t_in, &t_out) || !(t_out > 0) || (best && t_in > best->t))
            continue;
          auto hit = c->object->intersect(ray);
          if (!hit) continue;
          if (c->object->material.type == Material::kTransparent) {
            glass.push_back({*hit, c->object});
          } else if (!best || hit->t < best->t) {
            best = hit;
            hit_object = c->object;
            surface = 1;
          }
        }
        // the table when nearer than every object; the floor only where nothing else is
        const std::int8_t behind = rays.background[i];
        if (behind != 0 && behind != CameraRays::kFloor && (!best || rays.background_t[i] < best->t)) {
          best = rays.backgroundHit(i);
          hit_object = nullptr;
          surface = 2;
        } else if (behind == CameraRays::kFloor && !best) {
          best = rays.backgroundHit(i);
          surface = 3;
        }
        if (!glass.empty()) {
          glass.erase(std::remove_if(glass.begin(), glass.end(),
                                     [&](const Glass& g) { return best && !(g.hit.t < best->t); }),
                      glass.end());
          std::sort(glass.begin(), glass.end(), [](const Glass& a, const Glass& b) {
            return a.hit.t < b.hit.t || (a.hit.t == b.hit.t && a.object->id < b.object->id);
          });
        }
        std::array<std::uint8_t, 3> colour = background;
        double brightness = 1.0;
        if (best) {
          view.depth_m[i] = best->t;
          // Lambert with an ambient floor, so faces turned away from the light stay readable
          brightness = 0.3 + 0.7 * std::max(0.0, best->normal.dot(light));
          if (surface == 1) {
            colour = hit_object->colour_rgb;
            const MaterialModel& m = hit_object->material;
            if (m.type == Material::kDark) {
              if (!(pixelUniform(material_seed, i, hit_object->id, 0) < m.dark_returns)) view.depth_m[i] = 0;
            } else if (m.type == Material::kSpecular) {
              if (pixelUniform(material_seed, i, hit_object->id, 0) < m.specular_share)
                view.depth_m[i] = best->t + m.specular_behind_min_m +
                                  pixelUniform(material_seed, i, hit_object->id, 1) *
                                      (m.specular_behind_max_m - m.specular_behind_min_m);
            }
          } else if (surface == 2) {
            colour = spec.table.colour_rgb;
            if (spec.table.checker_m > 0) {
              const Eigen::Vector3d p = ray.origin + best->t * ray.direction;
              const long cell = static_cast<long>(std::floor(p.x() / spec.table.checker_m)) +
                                static_cast<long>(std::floor(p.y() / spec.table.checker_m));
              if (cell % 2 != 0) brightness *= 0.8;
            }
          } else {
            colour = spec.floor.colour_rgb;
          }
        }
        // the mask holds the nearest object, glass or not
        const RenderObject* front = !glass.empty() ? glass.front().object : surface == 1 ? hit_object : nullptr;
        if (front) {
          view.ids[i] = static_cast<std::uint16_t>(front->id);
          ++view.visible_pixels[front->id];
        }
        std::array<double, 3> rgb;
        for (std::size_t k = 0; k < 3; ++k) rgb[k] = shade(colour[k], brightness);
        if (!glass.empty()) {
          const double ray_norm = ray.direction.norm();
          // a grazing ray returns from the rim of the nearest glass that reflects it
          for (const Glass& g : glass) {
            const MaterialModel& m = g.object->material;
            if (std::abs(g.hit.normal.dot(ray.direction)) < m.rim_cos_max * ray_norm &&
                pixelUniform(material_seed, i, g.object->id, 2) < m.rim_probability) {
              view.depth_m[i] = g.hit.t;
              break;
            }
          }
          // the colour behind, tinted by each glass from the back to the front
          for (auto g = glass.rbegin(); g != glass.rend(); ++g) {
            const double lit = 0.3 + 0.7 * std::max(0.0, g->hit.normal.dot(light));
            const double tint = g->object->material.tint;
            for (std::size_t k = 0; k < 3; ++k) rgb[k] = (1 - tint) * rgb[k] + tint * shade(g->object->colour_rgb[k], lit);
          }
          for (std::size_t k = 0; k < 3; ++k) rgb[k] = std::clamp(std::round(rgb[k]), 0.0, 255.0);
        }
        for (std::size_t k = 0; k < 3; ++k) view.rgb[3 * i + k] = static_cast<std::uint8_t>(rgb[k]);
      }
    }
  }
  return view;
}

}  // namespace

struct FrameRenderer::Impl {
  std::vector<calib::CameraModel> models;  // as cast
  TrueBox table;
  bool floor = false;
  double floor_height_m = 0;
  std::vector<CameraRays> rays;
};

namespace {
bool sameCamera(const calib::CameraModel& a, const calib::CameraModel& b) {
  return a.width == b.width && a.height == b.height && a.K == b.K && a.distortion_model == b.distortion_model &&
         a.distortion == b.distortion && a.T_base_camera.matrix() == b.T_base_camera.matrix();
}
}  // namespace

FrameRenderer::FrameRenderer(const RenderSpec& spec) {
  auto impl = std::make_shared<Impl>();
  impl->table = spec.table.box();
  impl->floor = spec.floor.enabled;
  impl->floor_height_m = spec.floor.height_m;
  for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
    impl->models.push_back(spec.cameras[c].model);
    impl->rays.push_back(castRays(spec, c));
  }
  impl_ = std::move(impl);
}

CleanView FrameRenderer::render(const RenderSpec& spec, std::size_t camera_index) const {
  const TrueBox table = spec.table.box();
  const bool same_background = table.center_m == impl_->table.center_m && table.size_m == impl_->table.size_m &&
                               spec.floor.enabled == impl_->floor && spec.floor.height_m == impl_->floor_height_m;
  if (same_background && camera_index < impl_->models.size() &&
      sameCamera(impl_->models[camera_index], spec.cameras.at(camera_index).model))
    return renderObjects(spec, camera_index, spec.objects, impl_->rays[camera_index]);
  return renderObjects(spec, camera_index, spec.objects, castRays(spec, camera_index));
}

CleanView renderClean(const RenderSpec& spec, std::size_t camera_index, std::size_t frame_index) {
  const CameraRays rays = castRays(spec, camera_index);
  if (!spec.moving()) return renderObjects(spec, camera_index, spec.objects, rays);
  return renderObjects(spec, camera_index, spec.objectsAt(spec.frameTime(frame_index)), rays);
}

std::uint64_t noiseSeed(std::uint64_t spec_seed, std::size_t camera_index, std::size_t frame_index) {
  return detail::mixSeed(detail::mixSeed(spec_seed * 0x100000001b3ull + camera_index) + frame_index);
}

std::uint64_t materialSeed(std::uint64_t spec_seed, std::size_t camera_index) {
  // "material" in ASCII, so the stream differs from every frame's noise stream of the camera
  return detail::mixSeed(detail::mixSeed(spec_seed * 0x100000001b3ull + camera_index) ^ 0x6d6174657269616cull);
}

std::vector<double> applyNoise(const CleanView& clean, const NoiseModel& noise, std::uint64_t seed) {
  detail::Rng rng(seed);
  const int W = clean.width, H = clean.height, w = noise.edge_width_px;
  std::vector<double> out(clean.depth_m.size(), 0.0);
  const bool edges = w > 0 && (noise.edge_dropout > 0 || noise.flying_probability > 0);
  for (int v = 0; v < H; ++v) {
    for (int u = 0; u < W; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * W + u;
      const double z0 = clean.depth_m[i];
      if (!(z0 > 0)) continue;
      double z = z0;
      // a depth edge within w pixels: the neighbour across it that differs most
      bool near_edge = false;
      double other = 0;
      if (edges) {
        for (int dv = -w; dv <= w; ++dv) {
          for (int du = -w; du <= w; ++du) {
            const int uu = u + du, vv = v + dv;
            if (uu < 0 || vv < 0 || uu >= W || vv >= H) continue;
            const double zq = clean.depth_m[static_cast<std::size_t>(vv) * W + uu];
            if (!(zq > 0)) {
              near_edge = true;  // the silhouette against nothing
            } else if (std::abs(zq - z0) > noise.edge_threshold_m) {
              near_edge = true;
              if (std::abs(zq - z0) > std::abs(other - z0) || other == 0) other = zq;
            }
          }
        }
      }
      if (near_edge) {
        const double draw = rng.uniform();
        if (draw < noise.edge_dropout) continue;
        // rescale the remaining draw, so one number decides dropout and flying
        const double rest = (draw - noise.edge_dropout) / (1 - noise.edge_dropout);
        if (other > 0 && rest < noise.flying_probability) z = z0 + rng.uniform() * (other - z0);
      }
      if (noise.dropout > 0 && rng.uniform() < noise.dropout) continue;
      z += noise.sigma(z) * rng.normal();
      if (z < noise.min_depth_m || z > noise.max_depth_m) continue;
      out[i] = z;
    }
  }
  return out;
}

std::vector<std::uint16_t> quantizeDepth(const std::vector<double>& depth_m, double depth_scale_m) {
  std::vector<std::uint16_t> out(depth_m.size(), 0);
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    if (!(depth_m[i] > 0)) continue;
    const double units = std::round(depth_m[i] / depth_scale_m);
    if (units <= 65535) out[i] = static_cast<std::uint16_t>(units);
  }
  return out;
}

Eigen::Isometry3d perturbExtrinsic(const Eigen::Isometry3d& T_base_camera_true, const NoiseModel& noise,
                                   std::uint64_t seed) {
  detail::Rng rng(seed);
  auto direction = [&rng] {
    Eigen::Vector3d d(rng.normal(), rng.normal(), rng.normal());
    return d.norm() > 1e-12 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitX();
  };
  const Eigen::Vector3d axis = direction();
  const Eigen::Vector3d shift = direction();
  // the error acts in the camera frame: a rotation about the camera centre, then a shift
  Eigen::Isometry3d T_camera_written = Eigen::Isometry3d::Identity();
  T_camera_written.linear() = Eigen::AngleAxisd(noise.extrinsic_rotation_rad, axis).toRotationMatrix();
  T_camera_written.translation() = noise.extrinsic_translation_m * shift;
  return T_base_camera_true * T_camera_written;
}

perception::SceneDescription sceneDescription(const RenderSpec& spec) {
  perception::SceneDescription scene;
  scene.frame = "base";
  for (const auto& cam : spec.cameras) {
    perception::SceneCamera c;
    c.model = cam.model;
    c.model.T_base_camera = cam.T_base_camera_written;
    c.depth_scale_m = cam.depth_scale_m;
    scene.cameras.push_back(c);
  }
  scene.frames = spec.frames;
  if (spec.frame_rate_hz > 0) {
    scene.timestamps_file = "timestamps.csv";
    for (std::size_t f = 0; f < spec.frames.size(); ++f)
      scene.stamps_s.push_back(std::vector<double>(spec.cameras.size(), static_cast<double>(f) / spec.frame_rate_hz));
  }
  for (const auto& o : spec.objects) scene.objects.push_back({o.id, o.name, o.role, o.margin_m});
  return scene;
}

namespace {

std::string objText(const constraints::TriangleMesh& mesh, const std::string& name) {
  std::string out = "# " + name + ": object frame, metres (written by tangent render)\n";
  char line[128];
  for (const auto& v : mesh.vertices) {
    std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", v.x(), v.y(), v.z());
    out += line;
  }
  for (const auto& t : mesh.triangles) {
    std::snprintf(line, sizeof line, "f %d %d %d\n", t[0] + 1, t[1] + 1, t[2] + 1);
    out += line;
  }
  return out;
}

bool looksRendered(const fs::path& dir) {
  std::error_code ec;
  return fs::is_regular_file(dir / "ground_truth.yaml", ec) && fs::is_regular_file(dir / "scene.yaml", ec);
}

}  // namespace

Result<RenderSummary> renderScene(const RenderSpec& spec, const std::string& out_dir, MaskLayout layout, bool replace,
                                  const std::function<void(const RenderProgress&)>& progress) {
  using detail::Rng;
  const fs::path out = fs::path(out_dir).lexically_normal();
  auto error = [&](const std::string& why) { return Diagnostics{{out_dir, 0, 0, "", why}}; };
  if (out.empty() || out.filename().empty()) return error("output folder needs a name");
  std::error_code ec;
  const bool exists = fs::exists(out, ec);
  if (exists) {
    if (!fs::is_directory(out, ec)) return error("exists and is not a folder");
    if (!fs::is_empty(out, ec)) {
      if (!replace) return error("exists and is not empty (--force replaces a previous render)");
      if (!looksRendered(out))
        return error("refusing to replace it: it is not a previous render (no scene.yaml and ground_truth.yaml)");
    }
  }
  if (layout == MaskLayout::kPalette)
    for (const auto& o : spec.objects)
      if (o.id > 255)
        return error("object id " + std::to_string(o.id) + " does not fit a palette mask (ids 1..255); use --mask-layout binary");
  if (spec.cameras.empty()) return error("the spec has no cameras");

  // everything goes into a sibling temporary folder, renamed into place at the end
  const fs::path parent = out.has_parent_path() ? out.parent_path() : fs::path(".");
  fs::create_directories(parent, ec);
  if (ec) return error("cannot create the parent folder: " + ec.message());
  const fs::path tmp = parent / ("." + out.filename().string() + ".render-tmp");
  fs::remove_all(tmp, ec);
  fs::create_directories(tmp, ec);
  if (ec) return error("cannot create " + tmp.string() + ": " + ec.message());
  auto abandon = [&](Diagnostics errors) {
    std::error_code ignored;
    fs::remove_all(tmp, ignored);
    return errors;
  };
  RenderSummary summary;
  auto write = [&](const std::string& relative, const PngImage& image) -> Diagnostics {
    const fs::path path = tmp / relative;
    std::error_code e;
    fs::create_directories(path.parent_path(), e);
    if (e) return error("cannot create " + path.parent_path().string() + ": " + e.message());
    Diagnostics d = writePng(path.string(), image);
    if (d.empty()) summary.files.push_back(relative);
    return d;
  };

  const auto palette = davisPalette();
  const std::size_t frame_count = spec.frames.size();
  // a moving scene places the objects anew for every frame; frames whose poses repeat the
  // previous frame's (resting after the last keyframe) reuse its render
  std::vector<std::vector<RenderObject>> placed;
  std::vector<bool> same_as_previous(frame_count, false);
  if (spec.moving()) {
    for (std::size_t f = 0; f < frame_count; ++f) {
      placed.push_back(spec.objectsAt(spec.frameTime(f)));
      if (f == 0) continue;
      bool same = true;
      for (std::size_t i = 0; i < placed[f].size() && same; ++i)
        same = placed[f][i].T_base_object.matrix() == placed[f - 1][i].T_base_object.matrix();
      same_as_previous[f] = same;
    }
  }
  summary.frame_visible_pixels.assign(frame_count, {});
  for (std::size_t c = 0; c < spec.cameras.size(); ++c) {
    const auto start = std::chrono::steady_clock::now();
    const RenderCamera& cam = spec.cameras[c];
    const std::string name = cam.model.name;
    const CameraRays rays = castRays(spec, c);
    CleanView view = renderObjects(spec, c, spec.moving() ? placed[0] : spec.objects, rays);
    std::optional<CleanView> first;  // frame 0 of a moving scene: the summary's and the truth's top level
    if (spec.moving()) first = view;
    const int W = view.width, H = view.height;
    const std::size_t n = static_cast<std::size_t>(W) * H;

    for (std::size_t f = 0; f < frame_count; ++f) {
      const std::string& frame = spec.frames[f];
      if (spec.moving() && f > 0 && !same_as_previous[f]) view = renderObjects(spec, c, placed[f], rays);
      summary.frame_visible_pixels[f].push_back(view.visible_pixels);
      const auto depth = quantizeDepth(applyNoise(view, spec.noise, noiseSeed(spec.seed, c, f)), cam.depth_scale_m);
      Diagnostics d = write(name + "/depth/" + frame + ".png", PngImage{W, H, PngKind::kGray16, depth, {}});
      PngImage rgb{W, H, PngKind::kRgb8, std::vector<std::uint16_t>(view.rgb.begin(), view.rgb.end()), {}};
      if (d.empty()) d = write(name + "/rgb/" + frame + ".png", rgb);
      if (!d.empty()) return abandon(d);
      // a static scene has the same masks in every frame (SAM2 tracks them unchanged)
      if (layout == MaskLayout::kPalette) {
        PngImage mask{W, H, PngKind::kPalette8, std::vector<std::uint16_t>(view.ids.begin(), view.ids.end()), palette};
        d = write(name + "/masks/" + frame + ".png", mask);
      } else {
        for (const auto& o : spec.objects) {
          PngImage mask{W, H, PngKind::kGray8, std::vector<std::uint16_t>(n, 0), {}};
          for (std::size_t i = 0; i < n; ++i)
            if (view.ids[i] == o.id) mask.samples[i] = 255;
          char id[32];
          std::snprintf(id, sizeof id, "%03lld", o.id);
          d = write(layout == MaskLayout::kBinary ? name + "/masks/" + frame + "/" + id + ".png"
                                                  : name + "/masks/" + id + "/" + frame + ".png",
                    mask);
          if (!d.empty()) break;
        }
      }
      if (!d.empty()) return abandon(d);
    }
    long long object_pixels = 0;
    for (const auto& [id, count] : (first ? *first : view).visible_pixels) object_pixels += count;
    if (progress) {
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      progress({c, spec.cameras.size(), name, object_pixels, seconds});
    }
    summary.views.push_back(first ? std::move(*first) : std::move(view));
  }

  // meshes beside the ground truth (object frame, scaled), so the truth is self-contained
  std::map<long long, std::string> mesh_files;
  for (const auto& o : spec.objects) {
    if (o.shape != Shape::kMesh || !o.mesh) continue;
    const std::string relative = "meshes/" + std::to_string(o.id) + "_" + o.name + ".obj";
    fs::create_directories(tmp / "meshes", ec);
    Diagnostics d = tangent::detail::writeTextFileAtomic((tmp / relative).string(), objText(o.mesh->mesh(), o.name));
    if (!d.empty()) return abandon(d);
    mesh_files[o.id] = relative;
    summary.files.push_back(relative);
  }
  Diagnostics d = perception::saveSceneDescription(sceneDescription(spec), (tmp / "scene.yaml").string());
  if (d.empty())
    d = tangent::detail::writeTextFileAtomic((tmp / "ground_truth.yaml").string(),
                                             writeGroundTruth(spec, summary.views, mesh_files,
                                                              summary.frame_visible_pixels));
  if (!d.empty()) return abandon(d);
  summary.files.push_back("scene.yaml");
  if (spec.frame_rate_hz > 0) summary.files.push_back("timestamps.csv");
  summary.files.push_back("ground_truth.yaml");

  if (fs::exists(out, ec)) {
    fs::remove_all(out, ec);
    if (ec) return abandon(error("cannot remove the previous render: " + ec.message()));
  }
  fs::rename(tmp, out, ec);
  if (ec) return abandon(error("cannot move the render into place: " + ec.message()));
  return summary;
}

}  // namespace tangent::render
