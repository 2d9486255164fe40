#include "tangent/render/png.hpp"

#include <png.h>

#include <csetjmp>
#include <cstdio>

namespace tangent::render {
namespace {

int channels(PngKind kind) { return kind == PngKind::kRgb8 ? 3 : 1; }

// libpng reports errors by longjmp; only trivially destructible locals live in these two
// functions, so the jump skips no destructor.
const char* writeRows(std::FILE* file, const PngImage& image, const std::vector<png_bytep>& rows) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return "cannot create the PNG writer";
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    return "cannot create the PNG writer";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return "libpng failed while writing";
  }
  png_init_io(png, file);
  int colour_type = PNG_COLOR_TYPE_GRAY, bit_depth = 8;
  switch (image.kind) {
    case PngKind::kGray8: break;
    case PngKind::kGray16: bit_depth = 16; break;
    case PngKind::kPalette8: colour_type = PNG_COLOR_TYPE_PALETTE; break;
    case PngKind::kRgb8: colour_type = PNG_COLOR_TYPE_RGB; break;
  }
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), bit_depth,
               colour_type, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_color palette[256];
  if (image.kind == PngKind::kPalette8) {
    for (std::size_t i = 0; i < image.palette.size() && i < 256; ++i)
      palette[i] = {image.palette[i][0], image.palette[i][1], image.palette[i][2]};
    png_set_PLTE(png, info, palette, static_cast<int>(image.palette.size()));
  }
  png_set_compression_level(png, 6);  // level 9 is 3x slower for 1.5 % smaller depth files
  png_write_info(png, info);
  for (png_bytep row : rows) png_write_row(png, row);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return nullptr;
}

struct ReadHeader {
  png_uint_32 width = 0, height = 0;
  int bit_depth = 0, colour_type = 0, interlace = 0;
  int palette_size = 0;
  png_color palette[256];
};

const char* readRows(std::FILE* file, ReadHeader* header, std::vector<png_byte>* pixels) {
  png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (!png) return "cannot create the PNG reader";
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    return "cannot create the PNG reader";
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "not a readable PNG";
  }
  png_init_io(png, file);
  png_read_info(png, info);
  png_get_IHDR(png, info, &header->width, &header->height, &header->bit_depth, &header->colour_type,
               &header->interlace, nullptr, nullptr);
  const bool supported = header->interlace == PNG_INTERLACE_NONE &&
                         ((header->colour_type == PNG_COLOR_TYPE_GRAY && (header->bit_depth == 8 || header->bit_depth == 16)) ||
                          (header->colour_type == PNG_COLOR_TYPE_PALETTE && header->bit_depth == 8) ||
                          (header->colour_type == PNG_COLOR_TYPE_RGB && header->bit_depth == 8));
  if (!supported || header->width == 0 || header->height == 0 || header->width > 65535 || header->height > 65535) {
    png_destroy_read_struct(&png, &info, nullptr);
    return "unsupported PNG type (8/16-bit grey, 8-bit palette or 8-bit RGB, not interlaced)";
  }
  if (header->colour_type == PNG_COLOR_TYPE_PALETTE) {
    png_colorp plte = nullptr;
    if (png_get_PLTE(png, info, &plte, &header->palette_size) && plte)
      for (int i = 0; i < header->palette_size && i < 256; ++i) header->palette[i] = plte[i];
  }
  const std::size_t row_bytes = png_get_rowbytes(png, info);
  pixels->resize(row_bytes * header->height);
  for (png_uint_32 y = 0; y < header->height; ++y) png_read_row(png, pixels->data() + y * row_bytes, nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return nullptr;
}

}  // namespace

std::vector<std::array<std::uint8_t, 3>> davisPalette() {
  std::vector<std::array<std::uint8_t, 3>> palette(256);
  for (int i = 0; i < 256; ++i) {
    int r = 0, g = 0, b = 0, c = i;
    for (int j = 0; j < 8; ++j) {
      r |= ((c >> 0) & 1) << (7 - j);
      g |= ((c >> 1) & 1) << (7 - j);
      b |= ((c >> 2) & 1) << (7 - j);
      c >>= 3;
    }
    palette[static_cast<std::size_t>(i)] = {static_cast<std::uint8_t>(r), static_cast<std::uint8_t>(g),
                                            static_cast<std::uint8_t>(b)};
  }
  return palette;
}

Diagnostics writePng(const std::string& path, const PngImage& image) {
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height * channels(image.kind);
  if (image.width <= 0 || image.height <= 0 || image.samples.size() != n)
    return {{path, 0, 0, "", "PNG image has " + std::to_string(image.samples.size()) + " samples for " +
                                 std::to_string(image.width) + "x" + std::to_string(image.height)}};
  if (image.kind == PngKind::kPalette8 && (image.palette.empty() || image.palette.size() > 256))
    return {{path, 0, 0, "", "a palette PNG needs 1 to 256 palette entries"}};
  // rows as PNG stores them: 16-bit samples big-endian
  const int bytes = image.kind == PngKind::kGray16 ? 2 : 1;
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * channels(image.kind) * bytes;
  std::vector<png_byte> buffer(row_bytes * image.height);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint16_t s = image.samples[i];
    if (bytes == 2) {
      buffer[2 * i] = static_cast<png_byte>(s >> 8);
      buffer[2 * i + 1] = static_cast<png_byte>(s & 0xff);
    } else {
      if (s > 255) return {{path, 0, 0, "", "8-bit PNG sample " + std::to_string(s) + " is above 255"}};
      buffer[i] = static_cast<png_byte>(s);
    }
  }
  std::vector<png_bytep> rows(static_cast<std::size_t>(image.height));
  for (int y = 0; y < image.height; ++y) rows[static_cast<std::size_t>(y)] = buffer.data() + y * row_bytes;
  std::FILE* file = std::fopen(path.c_str(), "wb");
  if (!file) return {{path, 0, 0, "", "cannot open for writing"}};
  const char* why = writeRows(file, image, rows);
  const bool closed = std::fclose(file) == 0;
  if (why) return {{path, 0, 0, "", why}};
  if (!closed) return {{path, 0, 0, "", "cannot write (disk full?)"}};
  return {};
}

Result<PngImage> readPng(const std::string& path) {
  std::FILE* file = std::fopen(path.c_str(), "rb");
  if (!file) return Diagnostics{{path, 0, 0, "", "cannot open file"}};
  ReadHeader header;
  std::vector<png_byte> pixels;
  const char* why = readRows(file, &header, &pixels);
  std::fclose(file);
  if (why) return Diagnostics{{path, 0, 0, "", why}};
  PngImage image;
  image.width = static_cast<int>(header.width);
  image.height = static_cast<int>(header.height);
  if (header.colour_type == PNG_COLOR_TYPE_PALETTE) {
    image.kind = PngKind::kPalette8;
    for (int i = 0; i < header.palette_size; ++i)
      image.palette.push_back({header.palette[i].red, header.palette[i].green, header.palette[i].blue});
  } else if (header.colour_type == PNG_COLOR_TYPE_RGB) {
    image.kind = PngKind::kRgb8;
  } else {
    image.kind = header.bit_depth == 16 ? PngKind::kGray16 : PngKind::kGray8;
  }
  const std::size_t n = static_cast<std::size_t>(image.width) * image.height * channels(image.kind);
  image.samples.resize(n);
  for (std::size_t i = 0; i < n; ++i)
    image.samples[i] = header.bit_depth == 16 ? static_cast<std::uint16_t>((pixels[2 * i] << 8) | pixels[2 * i + 1])
                                              : pixels[i];
  return image;
}

}  // namespace tangent::render
