#include "tangent/perception/images.hpp"

#include <png.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <initializer_list>
#include <map>
#include <memory>

namespace tangent::perception {
namespace {

namespace fs = std::filesystem;

// Larger sides than any camera we know of are corrupt headers, not images; the pixel cap keeps a
// hostile header from asking for gigabytes before a single row is read.
constexpr png_uint_32 kMaxSide = 100000;
constexpr std::size_t kMaxPixels = std::size_t{1} << 28;

Diagnostic fileError(const std::string& path, std::string message) {
  Diagnostic d;
  d.file = path;
  d.message = std::move(message);
  return d;
}

std::string sizeText(int width, int height) { return std::to_string(width) + "x" + std::to_string(height); }

bool isFile(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec);
}

bool isDirectory(const fs::path& p) {
  std::error_code ec;
  return fs::is_directory(p, ec);
}

// A missing file gets its own message; OpenCV would only say that it could not decode it.
std::optional<Diagnostic> checkFile(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return fileError(path, "missing file");
  if (!fs::is_regular_file(path, ec)) return fileError(path, "is not a regular file");
  return std::nullopt;
}

bool hasPngSignature(const std::string& path) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return false;
  png_byte signature[8] = {};
  return std::fread(signature, 1, sizeof signature, file.get()) == sizeof signature &&
         png_sig_cmp(signature, 0, sizeof signature) == 0;
}

// ---- PNG through libpng: cv::imread turns palette PNGs into BGR, losing the indices (= ids)

struct PngContext {
  char message[256] = {};
};

[[noreturn]] void onPngError(png_structp png, png_const_charp message) {
  auto* ctx = static_cast<PngContext*>(png_get_error_ptr(png));
  std::snprintf(ctx->message, sizeof ctx->message, "%s", message);
  png_longjmp(png, 1);
}

// warnings (unknown ancillary chunks, gamma oddities) do not change the samples we read
void onPngWarning(png_structp, png_const_charp) {}

struct PngHeader {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0;   // as stored: 1, 2, 4, 8 or 16
  int color_type = 0;  // PNG_COLOR_TYPE_*
  int channels = 0;    // samples per pixel after unpacking
  std::size_t rowbytes = 0;
};

// The two stages below are the only frames png_longjmp crosses; they hold no object with a
// destructor, so jumping out of libpng is well defined (the C++ rule for setjmp/longjmp).
bool readPngHeaderStage(png_structp png, png_infop info, std::FILE* file, bool unpack, PngHeader* header) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_user_limits(png, kMaxSide, kMaxSide);
  png_read_info(png, info);
  header->width = png_get_image_width(png, info);
  header->height = png_get_image_height(png, info);
  header->bit_depth = png_get_bit_depth(png, info);
  header->color_type = png_get_color_type(png, info);
  if (!unpack) return true;
  // sub-byte samples become one byte each with their value kept (never rescaled to 0..255), so
  // palette indices and 1-bit binaries read as stored
  if (header->bit_depth < 8) png_set_packing(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  header->channels = png_get_channels(png, info);
  header->rowbytes = png_get_rowbytes(png, info);
  return true;
}

bool readPngRowsStage(png_structp png, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  // a file cut after the image data is still corrupt: reading to IEND checks the rest
  png_read_end(png, nullptr);
  return true;
}

struct PngReader {
  png_structp png = nullptr;
  png_infop info = nullptr;
  PngContext context;
  ~PngReader() {
    if (png) png_destroy_read_struct(&png, info ? &info : nullptr, nullptr);
  }
};

struct PngImage {
  PngHeader header;
  std::vector<std::uint16_t> samples;  // row-major, header.channels per pixel, values as stored
};

std::string describePng(const PngHeader& h) {
  const std::string bits = std::to_string(h.bit_depth) + "-bit ";
  switch (h.color_type) {
    case PNG_COLOR_TYPE_GRAY: return bits + "grey PNG";
    case PNG_COLOR_TYPE_GRAY_ALPHA: return bits + "grey+alpha PNG";
    case PNG_COLOR_TYPE_PALETTE: return bits + "palette PNG";
    case PNG_COLOR_TYPE_RGB: return bits + "RGB PNG";
    case PNG_COLOR_TYPE_RGB_ALPHA: return bits + "RGBA PNG";
    default: return "PNG of colour type " + std::to_string(h.color_type);
  }
}

// `unpack` false: only the header is read.
Result<PngImage> readPng(const std::string& path, bool unpack = true) {
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"), &std::fclose);
  if (!file) return Diagnostics{fileError(path, std::string("cannot open file: ") + std::strerror(errno))};
  PngReader reader;
  reader.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &reader.context, onPngError, onPngWarning);
  if (reader.png) reader.info = png_create_info_struct(reader.png);
  if (!reader.png || !reader.info) return Diagnostics{fileError(path, "out of memory starting the PNG decoder")};
  PngImage image;
  if (!readPngHeaderStage(reader.png, reader.info, file.get(), unpack, &image.header))
    return Diagnostics{fileError(path, std::string("corrupt PNG: ") + reader.context.message)};
  const PngHeader& h = image.header;
  if (!unpack) return image;
  const std::size_t pixels = std::size_t{h.width} * h.height;
  if (pixels > kMaxPixels || h.channels < 1 || h.channels > 4)
    return Diagnostics{fileError(path, "PNG of " + sizeText(static_cast<int>(h.width), static_cast<int>(h.height)) +
                                           " pixels is larger than this reader accepts")};
  std::vector<png_byte> bytes(h.rowbytes * h.height);
  std::vector<png_bytep> rows(h.height);
  for (png_uint_32 y = 0; y < h.height; ++y) rows[y] = bytes.data() + std::size_t{y} * h.rowbytes;
  if (!readPngRowsStage(reader.png, rows.data()))
    return Diagnostics{fileError(path, std::string("corrupt or truncated PNG: ") + reader.context.message)};
  // samples as stored; 16-bit PNG samples are big-endian
  const std::size_t count = pixels * static_cast<std::size_t>(h.channels);
  image.samples.resize(count);
  const bool wide = h.bit_depth == 16;
  for (png_uint_32 y = 0; y < h.height; ++y) {
    const png_byte* row = rows[y];
    std::uint16_t* out = image.samples.data() + std::size_t{y} * h.width * h.channels;
    const std::size_t n = std::size_t{h.width} * h.channels;
    for (std::size_t i = 0; i < n; ++i)
      out[i] = wide ? static_cast<std::uint16_t>((row[2 * i] << 8) | row[2 * i + 1]) : row[i];
  }
  return image;
}

// ---- other formats through OpenCV (TIFF depth, JPG colour)

std::string describeMat(const cv::Mat& m) {
  const char* depth = "unknown";
  switch (m.depth()) {
    case CV_8U: depth = "8-bit unsigned"; break;
    case CV_8S: depth = "8-bit signed"; break;
    case CV_16U: depth = "16-bit unsigned"; break;
    case CV_16S: depth = "16-bit signed"; break;
    case CV_32S: depth = "32-bit integer"; break;
    case CV_32F: depth = "32-bit float"; break;
    case CV_64F: depth = "64-bit float"; break;
    default: break;
  }
  return std::string(depth) + ", " + std::to_string(m.channels()) + "-channel image";
}

Result<cv::Mat> readWithOpenCV(const std::string& path, int flags) {
  cv::Mat m;
  try {
    m = cv::imread(path, flags);
  } catch (const std::exception& e) {
    return Diagnostics{fileError(path, std::string("cannot decode image: ") + e.what())};
  }
  if (m.empty()) return Diagnostics{fileError(path, "cannot decode image (corrupt file or unsupported format)")};
  return m;
}

const char* const kDepthExpected =
    "depth must be a 16-bit grey PNG (metres = value * depth_scale) or a 32-bit float TIFF (metres)";
const char* const kMaskExpected =
    "an instance mask must be a palette PNG (index = id) or an 8/16-bit grey image (value = id)";

// Any file holding one integer label per pixel (a mask or a per-object binary); colour files are
// refused because a colour cannot be turned into an id without guessing.
Result<InstanceMask> readLabels(const std::string& path, const char* expected) {
  if (auto missing = checkFile(path)) return Diagnostics{*missing};
  InstanceMask mask;
  if (hasPngSignature(path)) {
    auto png = readPng(path);
    if (!png) return png.errors();
    const PngHeader& h = png->header;
    if (h.color_type != PNG_COLOR_TYPE_GRAY && h.color_type != PNG_COLOR_TYPE_PALETTE)
      return Diagnostics{fileError(path, "is a " + describePng(h) + "; " + expected)};
    mask.width = static_cast<int>(h.width);
    mask.height = static_cast<int>(h.height);
    mask.ids.assign(png->samples.begin(), png->samples.end());
    return mask;
  }
  auto m = readWithOpenCV(path, cv::IMREAD_UNCHANGED);
  if (!m) return m.errors();
  if (m->channels() != 1 || (m->depth() != CV_8U && m->depth() != CV_16U))
    return Diagnostics{fileError(path, "is a " + describeMat(*m) + "; " + expected)};
  mask.width = m->cols;
  mask.height = m->rows;
  mask.ids.resize(static_cast<std::size_t>(m->cols) * m->rows);
  cv::Mat ids(m->rows, m->cols, CV_32S, mask.ids.data());  // wraps mask.ids, no copy
  m->convertTo(ids, CV_32S);
  return mask;
}

// ---- scene folder and BOP file names

// the first of `stem` + each extension that exists, or nullopt
std::optional<std::string> findWithExtension(const fs::path& dir, const std::string& stem,
                                             std::initializer_list<const char*> extensions) {
  for (const char* ext : extensions) {
    const fs::path p = dir / (stem + ext);
    if (isFile(p)) return p.string();
  }
  return std::nullopt;
}

// "007" -> 7; nullopt unless all digits and within uint32
std::optional<std::uint32_t> parseId(const std::string& text) {
  if (text.empty() || text.size() > 9) return std::nullopt;
  std::uint32_t v = 0;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    v = v * 10 + static_cast<std::uint32_t>(c - '0');
  }
  return v;
}

std::string padded6(long long value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%06lld", value);
  return buffer;
}

// Which files make up one view; missing required files have been reported already.
struct ViewFiles {
  std::string depth;
  std::string id_map;                                           // single-file mask layout
  std::vector<std::pair<std::uint32_t, std::string>> binaries;  // per-object layouts
  bool empty_mask = false;  // BOP image without instances: an all-background mask
  std::string mask_description;
  std::string rgb;
};

void folderFiles(const SceneDescription& scene, const SceneCamera& cam, const std::string& frame,
                 ViewFiles* files, Diagnostics* errors) {
  const fs::path cam_dir = fs::path(scene.root_dir) / cam.model.name;
  if (auto d = findWithExtension(cam_dir / "depth", frame, {".png", ".tif", ".tiff"})) {
    files->depth = *d;
  } else {
    errors->push_back(fileError((cam_dir / "depth" / (frame + ".png")).string(),
                                "missing depth image (also looked for .tif and .tiff)"));
  }

  const fs::path masks = cam_dir / "masks";
  if (auto m = findWithExtension(masks, frame, {".png"})) {
    files->id_map = *m;
    files->mask_description = *m;
  } else if (isDirectory(masks / frame)) {
    // <frame>/<id>.png, one binary per object
    files->mask_description = (masks / frame).string();
    std::error_code ec;
    const std::size_t errors_before = errors->size();
    for (const auto& entry : fs::directory_iterator(masks / frame, ec)) {
      const std::string name = entry.path().filename().string();
      if (name.empty() || name[0] == '.' || entry.path().extension() != ".png") continue;
      const auto id = parseId(entry.path().stem().string());
      if (!id) {
        errors->push_back(fileError(entry.path().string(),
                                    "per-object mask files must be named by the object id (digits, e.g. 3.png or 003.png)"));
        continue;
      }
      files->binaries.emplace_back(*id, entry.path().string());
    }
    if (ec) errors->push_back(fileError(files->mask_description, "cannot list folder: " + ec.message()));
    if (files->binaries.empty() && !ec && errors->size() == errors_before)
      errors->push_back(fileError(files->mask_description, "no per-object mask files <id>.png in the folder"));
  } else if (isDirectory(masks)) {
    // SAM2's <obj_id>/<frame>.png: one folder per object
    files->mask_description = masks.string();
    std::error_code ec;
    bool any_object_folder = false;
    for (const auto& entry : fs::directory_iterator(masks, ec)) {
      const auto id = parseId(entry.path().filename().string());
      if (!id || !isDirectory(entry.path())) continue;
      any_object_folder = true;
      if (auto f = findWithExtension(entry.path(), frame, {".png"})) files->binaries.emplace_back(*id, *f);
    }
    if (ec) {
      errors->push_back(fileError(masks.string(), "cannot list folder: " + ec.message()));
    } else if (files->binaries.empty()) {
      errors->push_back(fileError(
          (masks / (frame + ".png")).string(),
          any_object_folder ? "missing instance mask: no per-object folder masks/<id>/ holds " + frame + ".png"
                            : "missing instance mask (also looked for masks/" + frame + "/<id>.png and masks/<id>/" +
                                  frame + ".png)"));
    }
  } else {
    errors->push_back(fileError((masks / (frame + ".png")).string(),
                                "missing instance mask (also looked for masks/" + frame + "/<id>.png and masks/<id>/" +
                                    frame + ".png)"));
  }

  if (auto r = findWithExtension(cam_dir / "rgb", frame, {".png", ".jpg", ".jpeg"})) files->rgb = *r;
}

void bopFiles(const SceneDescription& scene, const SceneCamera& cam, ViewFiles* files, Diagnostics* errors) {
  const fs::path root(scene.root_dir);
  const std::string stem = padded6(cam.bop_image_id);
  if (auto d = findWithExtension(root / "depth", stem, {".png", ".tif", ".tiff"})) {
    files->depth = *d;
  } else {
    errors->push_back(fileError((root / "depth" / (stem + ".png")).string(),
                                "missing depth image of BOP image " + std::to_string(cam.bop_image_id) +
                                    " (also looked for .tif and .tiff)"));
  }
  files->mask_description = (root / "mask_visib").string();
  files->empty_mask = cam.bop_instance_ids.empty();
  for (std::size_t k = 0; k < cam.bop_instance_ids.size(); ++k) {
    const fs::path p = root / "mask_visib" / (stem + "_" + padded6(static_cast<long long>(k)) + ".png");
    if (!isFile(p)) {
      errors->push_back(fileError(p.string(), "missing visible-mask of instance " + std::to_string(k) +
                                                  " (scene_gt.json lists it for image " +
                                                  std::to_string(cam.bop_image_id) + ")"));
      continue;
    }
    files->binaries.emplace_back(cam.bop_instance_ids[k], p.string());
  }
  if (auto r = findWithExtension(root / "rgb", stem, {".png", ".jpg", ".jpeg"})) {
    files->rgb = *r;
  } else if (auto g = findWithExtension(root / "gray", stem, {".tif", ".tiff", ".png", ".jpg"})) {
    files->rgb = *g;
  }
}

}  // namespace

Result<DepthImage> readDepthImage(const std::string& path, double depth_scale_m) {
  if (!(std::isfinite(depth_scale_m) && depth_scale_m > 0))
    return Diagnostics{fileError(path, "depth scale must be a finite number > 0, got " + std::to_string(depth_scale_m))};
  if (auto missing = checkFile(path)) return Diagnostics{*missing};
  DepthImage depth;
  if (hasPngSignature(path)) {
    auto png = readPng(path);
    if (!png) return png.errors();
    const PngHeader& h = png->header;
    if (h.color_type != PNG_COLOR_TYPE_GRAY || h.bit_depth != 16)
      return Diagnostics{fileError(path, "is a " + describePng(h) + "; " + kDepthExpected)};
    depth.width = static_cast<int>(h.width);
    depth.height = static_cast<int>(h.height);
    depth.depth_m.resize(png->samples.size());
    // products in double: 65535 * 0.0001 is not exactly representable and float would round twice
    std::transform(png->samples.begin(), png->samples.end(), depth.depth_m.begin(),
                   [&](std::uint16_t v) { return static_cast<float>(v * depth_scale_m); });
    return depth;
  }
  auto m = readWithOpenCV(path, cv::IMREAD_UNCHANGED);
  if (!m) return m.errors();
  const bool uint16 = m->type() == CV_16UC1, float32 = m->type() == CV_32FC1;
  if (!uint16 && !float32) return Diagnostics{fileError(path, "is a " + describeMat(*m) + "; " + kDepthExpected)};
  depth.width = m->cols;
  depth.height = m->rows;
  depth.depth_m.resize(static_cast<std::size_t>(m->cols) * m->rows);
  for (int v = 0; v < m->rows; ++v) {
    float* out = depth.depth_m.data() + static_cast<std::size_t>(v) * m->cols;
    if (uint16) {
      const auto* in = m->ptr<std::uint16_t>(v);
      for (int u = 0; u < m->cols; ++u) out[u] = static_cast<float>(in[u] * depth_scale_m);
    } else {
      // one "no measurement" value downstream: NaN, Inf and negative depths all become 0
      const auto* in = m->ptr<float>(v);
      for (int u = 0; u < m->cols; ++u) out[u] = std::isfinite(in[u]) && in[u] > 0 ? in[u] : 0.0f;
    }
  }
  return depth;
}

Result<InstanceMask> readInstanceMask(const std::string& path) { return readLabels(path, kMaskExpected); }

Result<InstanceMask> mergeBinaryMasks(const std::vector<std::pair<std::uint32_t, std::string>>& id_and_path,
                                      std::size_t* overlap_pixels) {
  if (overlap_pixels) *overlap_pixels = 0;
  if (id_and_path.empty()) return Diagnostics{fileError("", "no per-object masks to merge")};
  Diagnostics errors;
  std::map<std::uint32_t, std::string> first_file_of_id;
  std::vector<std::pair<std::uint32_t, InstanceMask>> layers;
  std::string size_file;  // the file whose size the others must have
  int width = 0, height = 0;
  for (const auto& [id, path] : id_and_path) {
    if (id == 0) {
      errors.push_back(fileError(path, "object id 0 is the background and cannot have a mask"));
      continue;
    }
    if (auto [it, inserted] = first_file_of_id.emplace(id, path); !inserted) {
      errors.push_back(fileError(path, "object id " + std::to_string(id) + " already has a mask: " + it->second));
      continue;
    }
    auto m = readLabels(path, "a per-object mask must be a grey or palette PNG with values 0/1 or 0/255");
    if (!m) {
      errors.insert(errors.end(), m.errors().begin(), m.errors().end());
      continue;
    }
    if (size_file.empty()) {
      size_file = path;
      width = m->width;
      height = m->height;
    } else if (m->width != width || m->height != height) {
      errors.push_back(fileError(path, "is " + sizeText(m->width, m->height) + " but " + size_file + " is " +
                                           sizeText(width, height)));
      continue;
    }
    layers.emplace_back(id, std::move(m).value());
  }
  if (!errors.empty()) return errors;

  InstanceMask merged;
  merged.width = width;
  merged.height = height;
  merged.ids.assign(static_cast<std::size_t>(width) * height, 0);
  std::size_t overlaps = 0;
  for (const auto& [id, layer] : layers) {
    for (std::size_t i = 0; i < merged.ids.size(); ++i) {
      if (layer.ids[i] == 0) continue;
      if (merged.ids[i] != 0) {
        ++overlaps;
      } else {
        merged.ids[i] = id;
      }
    }
  }
  if (overlap_pixels) *overlap_pixels = overlaps;
  return merged;
}

Result<RgbImage> readRgbImage(const std::string& path) {
  if (auto missing = checkFile(path)) return Diagnostics{*missing};
  // IMREAD_COLOR resolves palettes, grey and 16-bit colour to 8-bit BGR
  auto m = readWithOpenCV(path, cv::IMREAD_COLOR);
  if (!m) return m.errors();
  RgbImage image;
  image.width = m->cols;
  image.height = m->rows;
  image.rgb.resize(static_cast<std::size_t>(m->cols) * m->rows * 3);
  cv::Mat rgb(m->rows, m->cols, CV_8UC3, image.rgb.data());  // wraps image.rgb, no copy
  cv::cvtColor(*m, rgb, cv::COLOR_BGR2RGB);
  return image;
}

Result<ImageSize> readImageSize(const std::string& path) {
  if (auto missing = checkFile(path)) return Diagnostics{*missing};
  if (hasPngSignature(path)) {
    auto png = readPng(path, /*unpack=*/false);
    if (!png) return png.errors();
    return ImageSize{static_cast<int>(png->header.width), static_cast<int>(png->header.height)};
  }
  auto m = readWithOpenCV(path, cv::IMREAD_UNCHANGED);
  if (!m) return m.errors();
  return ImageSize{m->cols, m->rows};
}

Result<View> loadView(const SceneDescription& scene, std::size_t camera_index, const std::string& frame) {
  if (camera_index >= scene.cameras.size())
    return Diagnostics{fileError(scene.root_dir, "camera index " + std::to_string(camera_index) +
                                                     " is out of range (the scene has " +
                                                     std::to_string(scene.cameras.size()) + " cameras)")};
  const SceneCamera& cam = scene.cameras[camera_index];
  Diagnostics errors;
  ViewFiles files;
  if (cam.layout == ImageLayout::kBop) {
    if (frame != kBopFrame)
      return Diagnostics{fileError(scene.root_dir, "a BOP camera has the single frame '" + std::string(kBopFrame) +
                                                       "', not '" + frame + "'")};
    bopFiles(scene, cam, &files, &errors);
  } else {
    // a frame name is a file stem: anything else would read outside the camera folder
    if (frame.empty() || frame == "." || frame == ".." || frame.find_first_of("/\\") != std::string::npos)
      return Diagnostics{fileError(scene.root_dir, "frame name '" + frame + "' must be a plain file name")};
    folderFiles(scene, cam, frame, &files, &errors);
  }

  View view;
  view.camera_index = camera_index;
  view.frame = frame;
  view.depth_path = files.depth;
  view.mask_path = files.mask_description;
  view.rgb_path = files.rgb;
  const auto keep_errors = [&](const Diagnostics& d) { errors.insert(errors.end(), d.begin(), d.end()); };

  bool have_depth = false, have_mask = false;
  if (!files.depth.empty()) {
    auto d = readDepthImage(files.depth, cam.depth_scale_m);
    if (d) {
      view.depth = std::move(d).value();
      have_depth = true;
    } else {
      keep_errors(d.errors());
    }
  }
  // the file a mask size is reported on: the id map, or the first per-object file
  std::string mask_file;
  if (!files.id_map.empty()) {
    mask_file = files.id_map;
    view.mask_files = {files.id_map};
    auto m = readInstanceMask(files.id_map);
    if (m) {
      view.mask = std::move(m).value();
      have_mask = true;
    } else {
      keep_errors(m.errors());
    }
  } else if (!files.binaries.empty()) {
    // increasing id order: the documented winner of overlaps, whatever the directory order
    std::sort(files.binaries.begin(), files.binaries.end());
    mask_file = files.binaries.front().second;
    for (const auto& b : files.binaries) view.mask_files.push_back(b.second);
    auto m = mergeBinaryMasks(files.binaries, &view.mask_overlap_pixels);
    if (m) {
      view.mask = std::move(m).value();
      have_mask = true;
    } else {
      keep_errors(m.errors());
    }
  } else if (files.empty_mask) {
    view.mask.width = cam.model.width;
    view.mask.height = cam.model.height;
    view.mask.ids.assign(static_cast<std::size_t>(cam.model.width) * cam.model.height, 0);
    have_mask = true;
  }
  if (!files.rgb.empty()) {
    auto c = readRgbImage(files.rgb);
    if (c) {
      view.rgb = std::move(c).value();
    } else {
      keep_errors(c.errors());
    }
  }

  // sizes: depth against the camera, mask and colour against the depth (or the camera)
  const int W = cam.model.width, H = cam.model.height;
  const std::string camera_size = "camera '" + cam.model.name + "' is " + sizeText(W, H);
  if (have_depth && (view.depth.width != W || view.depth.height != H))
    errors.push_back(fileError(files.depth, "depth image is " + sizeText(view.depth.width, view.depth.height) +
                                                " but " + camera_size));
  if (have_mask && !mask_file.empty() && (view.mask.width != W || view.mask.height != H)) {
    std::string against = camera_size;
    if (have_depth && view.depth.width == W && view.depth.height == H)
      against = "the depth image " + files.depth + " is " + sizeText(W, H);
    errors.push_back(fileError(mask_file, "mask is " + sizeText(view.mask.width, view.mask.height) + " but " + against));
  }
  if (view.rgb && (view.rgb->width != W || view.rgb->height != H))
    errors.push_back(fileError(files.rgb, "colour image is " + sizeText(view.rgb->width, view.rgb->height) +
                                              " but " + camera_size + " (overlays need the depth camera's pixels)"));
  if (!errors.empty()) return errors;
  return view;
}

}  // namespace tangent::perception
