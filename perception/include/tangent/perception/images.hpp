#pragma once
// One camera's images at one frame, decoded and checked: depth in metres, instance ids, and the
// optional colour image used only for report overlays. Readers handle every layout of
// perception/README.md#images and BOP; no OpenCV type appears here.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tangent/core/diagnostic.hpp"
#include "tangent/perception/scene_description.hpp"

namespace tangent::perception {

// Row-major, width * height values. 0 means "no measurement" (as in the PNGs); readers turn
// NaN/Inf/negative values of float TIFFs into 0 so that downstream code checks one thing.
struct DepthImage {
  int width = 0;
  int height = 0;
  std::vector<float> depth_m;
  float at(int u, int v) const { return depth_m[static_cast<std::size_t>(v) * width + u]; }
};

// Row-major instance ids; 0 is background.
struct InstanceMask {
  int width = 0;
  int height = 0;
  std::vector<std::uint32_t> ids;
  std::uint32_t at(int u, int v) const { return ids[static_cast<std::size_t>(v) * width + u]; }
};

// 8-bit RGB, row-major, 3 bytes per pixel.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;
};

// uint16 PNG (metres = value * depth_scale_m) or 32-bit float TIFF (metres; the scale is ignored).
Result<DepthImage> readDepthImage(const std::string& path, double depth_scale_m);
// DAVIS palette PNG (pixel = palette index = id), 8- or 16-bit grey PNG (pixel = id).
Result<InstanceMask> readInstanceMask(const std::string& path);
// One binary PNG per object (0/1 or 0/255, any non-zero is "in"), merged into one id map.
// A pixel claimed by two objects keeps the first id and is counted in *overlap_pixels.
Result<InstanceMask> mergeBinaryMasks(const std::vector<std::pair<std::uint32_t, std::string>>& id_and_path,
                                      std::size_t* overlap_pixels = nullptr);
// PNG or JPG (anything OpenCV decodes), converted to RGB order; grey files become grey RGB.
Result<RgbImage> readRgbImage(const std::string& path);

// Width and height of an image file without keeping its pixels: from the header for PNGs,
// by decoding otherwise. BOP's scene_camera.json has no image size; its depth image does.
struct ImageSize {
  int width = 0;
  int height = 0;
};
Result<ImageSize> readImageSize(const std::string& path);

// The decoded images of camera `camera_index` at `frame`, with depth and mask sizes checked
// against each other and against the camera model. Mask layouts tried, in order:
//   <camera>/masks/<frame>.png                      palette or grey id map
//   <camera>/masks/<frame>/<id>.png                 per-object binary, id may be zero-padded
//   <camera>/masks/<id>/<frame>.png                 SAM2's <obj_id:03d>/<frame>.png layout
// The first layout found wins; per-object files are merged in increasing id order, so the smaller
// id keeps a pixel claimed twice. Depth is <camera>/depth/<frame>.png (or .tif/.tiff, float
// metres). The RGB image (<camera>/rgb/<frame>.png|jpg) is optional; depth and masks are
// required. A BOP camera (SceneCamera::layout == kBop) reads depth/<im:06d>.png|tif,
// mask_visib/<im:06d>_<gt:06d>.png and rgb/ or gray/ of its image id instead, and its only frame
// is kBopFrame. Every problem (missing or corrupt file, size mismatch) is one Diagnostic naming
// the file; all of them are collected before returning.
struct View {
  std::size_t camera_index = 0;
  std::string frame;
  DepthImage depth;
  InstanceMask mask;
  std::optional<RgbImage> rgb;
  std::string depth_path, mask_path, rgb_path;  // what was read (for messages and reports)
  // per-object layouts: the files merged into `mask` (mask_path is then their folder), and the
  // pixels two objects claimed (kept by the smaller id)
  std::vector<std::string> mask_files;
  std::size_t mask_overlap_pixels = 0;
};
Result<View> loadView(const SceneDescription& scene, std::size_t camera_index, const std::string& frame);

}  // namespace tangent::perception
