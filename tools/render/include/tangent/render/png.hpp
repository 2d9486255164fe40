#pragma once
// PNG writing and reading through libpng: 16-bit grey (depth), 8-bit palette (DAVIS masks; OpenCV
// cannot write these), 8-bit grey (binary masks) and 8-bit RGB. Output is deterministic: fixed
// compression level and filters, no timestamps or text chunks.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::render {

enum class PngKind { kGray8, kGray16, kPalette8, kRgb8 };

// Decoded as stored: palette images give their indices (not colours), 16-bit grey its values.
struct PngImage {
  int width = 0;
  int height = 0;
  PngKind kind = PngKind::kGray8;
  std::vector<std::uint16_t> samples;  // width * height * channels (channels = 3 for RGB)
  std::vector<std::array<std::uint8_t, 3>> palette;  // kPalette8 only
};

// The 256-colour palette of the DAVIS / PASCAL VOC annotations (index bits spread over R, G, B),
// which SAM2's tools read and write: index 0 black, 1 dark red, 2 dark green, ...
std::vector<std::array<std::uint8_t, 3>> davisPalette();

// `samples` as in PngImage; the palette is required for kPalette8. Writes `path` directly (the
// caller provides atomicity by writing into a temporary folder).
Diagnostics writePng(const std::string& path, const PngImage& image);
Result<PngImage> readPng(const std::string& path);

}  // namespace tangent::render
