#include "tangent/perception/bop.hpp"

#include <Eigen/SVD>

#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <utility>

#include "tangent/core/yaml_reader.hpp"
#include "tangent/perception/images.hpp"

namespace tangent::perception {
namespace {

namespace fs = std::filesystem;
using detail::YamlNode;
using detail::YamlReader;

constexpr double kMetresPerMillimetre = 1e-3;
// keeps obj_id * kBopInstanceStride + n inside the uint32 ids of an InstanceMask
constexpr long long kMaxObjectId = 4000000;

std::string padded6(long long value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%06lld", value);
  return buffer;
}

Diagnostic fileError(const std::string& path, const std::string& key, std::string message) {
  Diagnostic d;
  d.file = path;
  d.key = key;
  d.message = std::move(message);
  return d;
}

// What scene_camera.json and scene_gt.json say about one listed image.
struct BopImage {
  // the entry is copy-constructed, never assigned: assigning a yaml-cpp node aliases it, and
  // throws when the key was missing
  BopImage(int image_id, YamlNode entry) : id(image_id), camera_entry(std::move(entry)) {}
  int id = 0;
  YamlNode camera_entry;  // for errors reported after parsing
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  double depth_scale_mm = 1.0;
  std::optional<Eigen::Isometry3d> T_camera_world;
  std::vector<long long> obj_ids;  // scene_gt.json order
};

// the nearest rotation (SVD), after checking the input is one up to the printing precision
std::optional<Eigen::Matrix3d> readRotation(YamlReader& r, const YamlNode& n) {
  auto v = r.numbers(n, 9);
  if (!v) return std::nullopt;
  Eigen::Matrix3d R;
  R << (*v)[0], (*v)[1], (*v)[2], (*v)[3], (*v)[4], (*v)[5], (*v)[6], (*v)[7], (*v)[8];
  const double orthogonality = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(orthogonality <= kBopRotationTolerance) || !(R.determinant() > 0)) {
    r.error(n, "is not a rotation matrix (|R^T R - I| = " + std::to_string(orthogonality) +
                   ", det = " + std::to_string(R.determinant()) + ")");
    return std::nullopt;
  }
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  return Eigen::Matrix3d(svd.matrixU() * svd.matrixV().transpose());
}

void readCameraEntry(YamlReader& r, const YamlNode& entry, BopImage* image) {
  if (!r.expectMap(entry)) return;
  const YamlNode K = r.required(entry, "cam_K");
  if (auto k = r.numbers(K, 9)) {
    image->K << (*k)[0], (*k)[1], (*k)[2], (*k)[3], (*k)[4], (*k)[5], (*k)[6], (*k)[7], (*k)[8];
    if (!((*k)[0] > 0) || !((*k)[4] > 0)) {
      r.error(K, "focal lengths fx (cam_K[0]) and fy (cam_K[4]) must be > 0");
    } else if ((*k)[3] != 0 || (*k)[6] != 0 || (*k)[7] != 0 || (*k)[8] != 1) {
      r.error(K, "must be [fx, s, cx, 0, fy, cy, 0, 0, 1] (row-major)");
    }
  }
  if (auto s = r.positive(r.required(entry, "depth_scale"))) image->depth_scale_mm = *s;
  const YamlNode R = r.optional(entry, "cam_R_w2c"), t = r.optional(entry, "cam_t_w2c");
  if (R.present() != t.present()) {
    r.error(R.present() ? t : R, "missing: cam_R_w2c and cam_t_w2c come together");
    return;
  }
  if (!R.present()) return;
  auto rotation = readRotation(r, R);
  auto translation = r.vector3(t);
  if (!rotation || !translation) return;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = *rotation;
  T.translation() = *translation * kMetresPerMillimetre;
  image->T_camera_world = T;
}

void readGtEntry(YamlReader& r, const YamlNode& entry, BopImage* image) {
  for (const auto& item : r.items(entry)) {
    if (!r.expectMap(item)) continue;
    const YamlNode id = r.required(item, "obj_id");
    if (auto v = r.integer(id)) {
      if (*v < 1 || *v > kMaxObjectId) {
        r.error(id, "must be between 1 and " + std::to_string(kMaxObjectId) + ", got " + std::to_string(*v));
      } else {
        image->obj_ids.push_back(*v);
      }
    }
  }
}

}  // namespace

Result<SceneDescription> readBopScene(const std::string& scene_dir, const std::vector<int>& image_ids) {
  if (image_ids.empty())
    return Diagnostics{fileError(scene_dir, "image_ids",
                                 "no image ids given: list the BOP images to fuse (keys of scene_camera.json)")};
  {
    Diagnostics errors;
    std::set<int> seen;
    for (int id : image_ids) {
      if (id < 0) errors.push_back(fileError(scene_dir, "image_ids", "image id " + std::to_string(id) + " is negative"));
      if (!seen.insert(id).second)
        errors.push_back(fileError(scene_dir, "image_ids", "image id " + std::to_string(id) + " is listed twice"));
    }
    std::error_code ec;
    if (!fs::is_directory(scene_dir, ec)) errors.push_back(fileError(scene_dir, "", "not a BOP scene folder"));
    if (!errors.empty()) return errors;
  }

  // both JSON files, every problem of both reported together
  const fs::path root(scene_dir);
  const std::string camera_file = (root / "scene_camera.json").string();
  const std::string gt_file = (root / "scene_gt.json").string();
  Diagnostics errors;
  const auto camera_text = detail::readTextFile(camera_file, &errors);
  const auto gt_text = detail::readTextFile(gt_file, &errors);
  if (!errors.empty()) return errors;
  YamlReader rc(camera_file, &errors), rg(gt_file, &errors);
  const auto camera_root = rc.parse(*camera_text);
  const auto gt_root = rg.parse(*gt_text);
  if (!camera_root || !gt_root) return errors;

  std::vector<BopImage> images;
  for (int id : image_ids) {
    const std::string key = std::to_string(id);
    BopImage image(id, rc.optional(*camera_root, key.c_str()));
    if (!image.camera_entry.node.IsDefined()) {
      rc.error(image.camera_entry, "no entry for image id " + key);
    } else {
      readCameraEntry(rc, image.camera_entry, &image);
    }
    const YamlNode gt = rg.optional(*gt_root, key.c_str());
    if (!gt.node.IsDefined()) {
      rg.error(gt, "no entry for image id " + key);
    } else {
      readGtEntry(rg, gt, &image);
    }
    images.push_back(std::move(image));
  }
  if (!errors.empty()) return errors;

  // one frame for all: BOP's world when every image has a pose, else the only camera's own
  std::size_t posed = 0;
  for (const auto& im : images) posed += im.T_camera_world.has_value();
  if (posed != 0 && posed != images.size()) {
    for (const auto& im : images)
      if (!im.T_camera_world)
        rc.error(rc.optional(im.camera_entry, "cam_R_w2c"),
                 "missing: other listed images have world poses, so every one needs cam_R_w2c and cam_t_w2c");
    return errors;
  }
  if (posed == 0 && images.size() > 1) {
    rc.error(rc.optional(images[1].camera_entry, "cam_R_w2c"),
             "missing: without world poses (cam_R_w2c, cam_t_w2c) only one image can be used, " +
                 std::to_string(images.size()) + " are listed");
    return errors;
  }

  // instance ids: obj_id unless some image holds an object twice
  bool repeated = false;
  for (const auto& im : images) {
    std::set<long long> seen;
    for (long long obj : im.obj_ids) repeated = repeated || !seen.insert(obj).second;
  }

  SceneDescription scene;
  scene.root_dir = scene_dir;
  scene.frames = {kBopFrame};
  scene.frame = posed ? "world" : "im" + padded6(images.front().id);
  std::map<long long, std::string> object_names;
  for (const auto& im : images) {
    SceneCamera cam;
    cam.layout = ImageLayout::kBop;
    cam.bop_image_id = im.id;
    cam.model.name = "im" + padded6(im.id);
    cam.model.K = im.K;
    cam.depth_scale_m = im.depth_scale_mm * kMetresPerMillimetre;
    if (im.T_camera_world) cam.model.T_base_camera = im.T_camera_world->inverse();
    std::map<long long, long long> count_of_object;
    for (long long obj : im.obj_ids) {
      const long long n = ++count_of_object[obj];
      const long long id = repeated ? obj * kBopInstanceStride + n : obj;
      if (repeated && n >= kBopInstanceStride) {
        rg.error(rg.optional(*gt_root, std::to_string(im.id).c_str()),
                 "object " + std::to_string(obj) + " has more than " + std::to_string(kBopInstanceStride - 1) +
                     " instances");
        break;
      }
      cam.bop_instance_ids.push_back(static_cast<std::uint32_t>(id));
      object_names.emplace(id, "obj_" + padded6(obj) + (repeated ? "_" + std::to_string(n) : std::string()));
    }
    // the size comes from the depth image: scene_camera.json has none
    const std::string stem = padded6(im.id);
    std::string depth_path = (root / "depth" / (stem + ".png")).string();
    for (const char* ext : {".png", ".tif", ".tiff"}) {
      std::error_code ec;
      const fs::path p = root / "depth" / (stem + ext);
      if (fs::is_regular_file(p, ec)) {
        depth_path = p.string();
        break;
      }
    }
    if (auto size = readImageSize(depth_path)) {
      cam.model.width = size->width;
      cam.model.height = size->height;
      if (const std::string why = cam.model.check(); !why.empty())
        rc.error(rc.optional(im.camera_entry, "cam_K"), "camera of image " + std::to_string(im.id) + ": " + why);
    } else {
      for (Diagnostic d : size.errors()) {
        d.message = "depth image of BOP image " + std::to_string(im.id) + ": " + d.message;
        errors.push_back(std::move(d));
      }
    }
    scene.cameras.push_back(std::move(cam));
  }
  if (!errors.empty()) return errors;
  for (const auto& [id, name] : object_names) scene.objects.push_back({id, name, ObjectRole::kObstacle, 0.0});
  return scene;
}

}  // namespace tangent::perception
