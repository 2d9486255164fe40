#pragma once
// 8-bit images as plain buffers, so the public calib headers stay free of OpenCV, and the file
// I/O calibration needs: decode a photo, write a PNG without ever leaving a partial file.

#include <cstdint>
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::calib {

// Row-major, `channels` bytes per pixel (1 = grey, 3 = RGB in that order).
struct Image8 {
  int width = 0;
  int height = 0;
  int channels = 1;
  std::vector<std::uint8_t> pixels;

  Image8() = default;
  Image8(int w, int h, int c, std::uint8_t fill = 0)
      : width(w), height(h), channels(c), pixels(static_cast<std::size_t>(w) * h * c, fill) {}
  std::uint8_t& at(int x, int y, int c = 0) {
    return pixels[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
  std::uint8_t at(int x, int y, int c = 0) const {
    return pixels[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
  bool empty() const { return pixels.empty(); }
};

// Any format OpenCV decodes (PNG, JPEG, BMP, TIFF), converted to grey. Errors name the file.
Result<Image8> readGrayImage(const std::string& path);

// Writes a PNG through a temporary file in the same folder and a rename: either the whole new
// file or the old state, never a partial file. Empty when written, else why not (naming `path`).
Diagnostics writePng(const std::string& path, const Image8& image);

// Same guarantee for text files.
Diagnostics writeTextAtomic(const std::string& path, const std::string& text);

// The photos of a calibration run: regular files with an image extension, sorted by name; no
// such folder, or no image in it, is an error naming the folder.
Result<std::vector<std::string>> listImages(const std::string& dir);

}  // namespace tangent::calib
