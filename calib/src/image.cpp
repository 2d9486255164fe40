#include "tangent/calib/image.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <unistd.h>

namespace tangent::calib {

namespace fs = std::filesystem;

Result<Image8> readGrayImage(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) return Diagnostic{path, 0, 0, "", "image not found"};
  cv::Mat m;
  try {
    m = cv::imread(path, cv::IMREAD_GRAYSCALE);
  } catch (const cv::Exception& e) {
    return Diagnostic{path, 0, 0, "", std::string("cannot decode image: ") + e.what()};
  }
  if (m.empty()) return Diagnostic{path, 0, 0, "", "cannot decode image (not a PNG/JPEG/BMP/TIFF file?)"};
  Image8 out(m.cols, m.rows, 1);
  for (int y = 0; y < m.rows; ++y) std::memcpy(&out.at(0, y), m.ptr<std::uint8_t>(y), static_cast<std::size_t>(m.cols));
  return out;
}

namespace {
// empty when written, else why not
std::string writeBytesAtomic(const std::string& path, const char* data, std::size_t size) {
  const fs::path target(path);
  std::error_code ec;
  if (target.has_parent_path() && !fs::is_directory(target.parent_path(), ec))
    return "folder does not exist: " + target.parent_path().string();
  // temp name unique per process, in the same folder so that rename is atomic
  const fs::path tmp = target.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return std::string("cannot write: ") + std::strerror(errno);
    out.write(data, static_cast<std::streamsize>(size));
    out.flush();
    if (!out) {
      fs::remove(tmp, ec);
      return "write failed (disk full?)";
    }
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return "cannot replace file: " + ec.message();
  }
  return {};
}
}  // namespace

Diagnostics writePng(const std::string& path, const Image8& image) {
  auto problem = [&](const std::string& why) { return Diagnostics{{path, 0, 0, "", why}}; };
  if (image.empty() || (image.channels != 1 && image.channels != 3))
    return problem("empty image or unsupported channel count");
  cv::Mat m(image.height, image.width, image.channels == 1 ? CV_8UC1 : CV_8UC3,
            const_cast<std::uint8_t*>(image.pixels.data()));
  cv::Mat bgr;
  if (image.channels == 3)
    cv::cvtColor(m, bgr, cv::COLOR_RGB2BGR);
  else
    bgr = m;
  std::vector<std::uint8_t> bytes;
  if (!cv::imencode(".png", bgr, bytes)) return problem("PNG encoding failed");
  const std::string why = writeBytesAtomic(path, reinterpret_cast<const char*>(bytes.data()), bytes.size());
  return why.empty() ? Diagnostics{} : problem(why);
}

Diagnostics writeTextAtomic(const std::string& path, const std::string& text) {
  const std::string why = writeBytesAtomic(path, text.data(), text.size());
  if (why.empty()) return {};
  return {{path, 0, 0, "", why}};
}

Result<std::vector<std::string>> listImages(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return Diagnostic{dir, 0, 0, "", "image folder not found"};
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir, ec)) {
    if (!e.is_regular_file()) continue;
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".bmp" || ext == ".tif" || ext == ".tiff")
      out.push_back(e.path().string());
  }
  if (ec) return Diagnostic{dir, 0, 0, "", "cannot list folder: " + ec.message()};
  std::sort(out.begin(), out.end());
  if (out.empty()) return Diagnostic{dir, 0, 0, "", "no images (.png, .jpg, .bmp, .tif) in folder"};
  return out;
}

}  // namespace tangent::calib
