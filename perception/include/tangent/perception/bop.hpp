#pragma once
// A BOP-format scene (https://github.com/thodan/bop_toolkit, docs/bop_datasets_format.md) read as
// a SceneDescription, so the pipeline fuses BOP images like the cameras of a scene folder.
//
//   <scene_dir>/scene_camera.json   per image id: cam_K (row-major 3x3, pixels), depth_scale
//                                   (depth unit in mm: metres = value * depth_scale / 1000),
//                                   optional cam_R_w2c (row-major 3x3) and cam_t_w2c (mm)
//   <scene_dir>/scene_gt.json       per image id: the instances [{obj_id, ...}, ...] in order
//   <scene_dir>/depth/<im:06d>.png  (or .tif)
//   <scene_dir>/mask_visib/<im:06d>_<gt:06d>.png   visible mask of instance <gt> of image <im>
//   <scene_dir>/rgb/<im:06d>.png|jpg or gray/<im:06d>.tif   optional, for overlays
//
// Every listed image becomes one SceneCamera named "im<im:06d>" (layout kBop) with the single
// frame kBopFrame. Frames: when every listed image has cam_R_w2c/cam_t_w2c the scene frame is
// "world" (T_base_camera = T_world_camera, the inverse of the w2c pose, in metres); when none
// has, only one image can be used and the scene frame is that camera's ("im<im:06d>", identity).
//
// Instance ids in the masks: the obj_id itself when no listed image holds an object twice;
// otherwise every instance is obj_id * kBopInstanceStride + n, n = 1, 2, ... counting that
// object's instances in scene_gt.json order within the image. BOP lists a static scene's
// instances in the same order in every image, so n names the same physical instance across
// images. SceneObjects (all obstacles) are named "obj_<obj_id:06d>", with "_<n>" appended under
// the second encoding.
//
// JSON is read with yaml-cpp (JSON is YAML 1.2), so every error names file, line and key
// ("17.cam_K"). The depth images' sizes are read here, because scene_camera.json has none.

#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"
#include "tangent/perception/scene_description.hpp"

namespace tangent::perception {

inline constexpr long long kBopInstanceStride = 1000;
// world rotations of BOP files carry 7 to 8 significant digits: accepted within this and
// re-orthonormalised, so later code can rely on an exact rotation
inline constexpr double kBopRotationTolerance = 1e-4;

Result<SceneDescription> readBopScene(const std::string& scene_dir, const std::vector<int>& image_ids);

}  // namespace tangent::perception
