#pragma once
// Test image writers that do not share code with the readers under test: PNGs through libpng's
// write API (palette, grey 1/8/16-bit, RGB, optionally interlaced) and TIFFs encoded by hand
// (uncompressed, one strip), so a reader bug cannot be mirrored by the writer.
#include <gtest/gtest.h>
#include <png.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace tangent::testing {

struct PngSpec {
  int width = 0;
  int height = 0;
  int bit_depth = 8;
  int color_type = PNG_COLOR_TYPE_GRAY;
  bool interlaced = false;
  std::vector<std::uint16_t> samples;  // row-major, channels per pixel
  std::vector<png_color> palette;      // PNG_COLOR_TYPE_PALETTE only
};

namespace detail {
// the only frame png_longjmp crosses: no object with a destructor lives here
inline bool writePngStage(png_structp png, png_infop info, std::FILE* file, const PngSpec* spec,
                          png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(spec->width), static_cast<png_uint_32>(spec->height),
               spec->bit_depth, spec->color_type,
               spec->interlaced ? PNG_INTERLACE_ADAM7 : PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  if (spec->color_type == PNG_COLOR_TYPE_PALETTE)
    png_set_PLTE(png, info, spec->palette.data(), static_cast<int>(spec->palette.size()));
  png_write_info(png, info);
  if (spec->interlaced) png_set_interlace_handling(png);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  return true;
}
}  // namespace detail

inline int pngChannels(int color_type) {
  switch (color_type) {
    case PNG_COLOR_TYPE_GRAY_ALPHA: return 2;
    case PNG_COLOR_TYPE_RGB: return 3;
    case PNG_COLOR_TYPE_RGB_ALPHA: return 4;
    default: return 1;
  }
}

inline void writePng(const std::string& path, const PngSpec& spec) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  const int channels = pngChannels(spec.color_type);
  ASSERT_EQ(spec.samples.size(), static_cast<std::size_t>(spec.width) * spec.height * channels) << path;
  // pack samples into PNG rows: sub-byte samples MSB first, 16-bit big-endian
  const std::size_t row_bits = static_cast<std::size_t>(spec.width) * channels * spec.bit_depth;
  const std::size_t rowbytes = (row_bits + 7) / 8;
  std::vector<png_byte> bytes(rowbytes * spec.height, 0);
  std::vector<png_bytep> rows(spec.height);
  for (int y = 0; y < spec.height; ++y) {
    png_bytep row = bytes.data() + rowbytes * y;
    rows[y] = row;
    for (int i = 0; i < spec.width * channels; ++i) {
      const std::uint16_t v = spec.samples[static_cast<std::size_t>(y) * spec.width * channels + i];
      if (spec.bit_depth == 16) {
        row[2 * i] = static_cast<png_byte>(v >> 8);
        row[2 * i + 1] = static_cast<png_byte>(v & 0xff);
      } else if (spec.bit_depth == 8) {
        row[i] = static_cast<png_byte>(v);
      } else {
        const int per_byte = 8 / spec.bit_depth;
        const int shift = 8 - spec.bit_depth * (i % per_byte + 1);
        row[i / per_byte] = static_cast<png_byte>(row[i / per_byte] | (v << shift));
      }
    }
  }
  std::FILE* file = std::fopen(path.c_str(), "wb");
  ASSERT_NE(file, nullptr) << path;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png_create_info_struct(png);
  const bool ok = detail::writePngStage(png, info, file, &spec, rows.data());
  png_destroy_write_struct(&png, &info);
  std::fclose(file);
  ASSERT_TRUE(ok) << "libpng failed writing " << path;
}

// grey PNG of `bit_depth` from row-major values
inline void writeGreyPng(const std::string& path, int width, int height, int bit_depth,
                         std::vector<std::uint16_t> values) {
  PngSpec s;
  s.width = width;
  s.height = height;
  s.bit_depth = bit_depth;
  s.color_type = PNG_COLOR_TYPE_GRAY;
  s.samples = std::move(values);
  writePng(path, s);
}

// Baseline TIFF, little-endian, one uncompressed strip of `bits`-bit samples; sample_format 1 is
// unsigned integer, 3 is IEEE float (TIFF 6.0 tag 339).
inline void writeTiff(const std::string& path, int width, int height, int channels, int bits, int sample_format,
                      const void* data) {
  std::filesystem::create_directories(std::filesystem::path(path).parent_path());
  const std::uint32_t image_bytes = static_cast<std::uint32_t>(width) * height * channels * (bits / 8);
  std::vector<unsigned char> out;
  auto u16 = [&](std::uint32_t v) {
    out.push_back(static_cast<unsigned char>(v & 0xff));
    out.push_back(static_cast<unsigned char>((v >> 8) & 0xff));
  };
  auto u32 = [&](std::uint32_t v) {
    u16(v & 0xffff);
    u16(v >> 16);
  };
  // header, then the pixels, then the IFD (and the BitsPerSample array when channels > 1)
  out.push_back('I');
  out.push_back('I');
  u16(42);
  const std::uint32_t data_offset = 8;
  const std::uint32_t bits_offset = data_offset + image_bytes;
  const std::uint32_t ifd_offset = bits_offset + (channels > 1 ? 2u * channels : 0u);
  u32(ifd_offset);
  const auto* bytes = static_cast<const unsigned char*>(data);
  out.insert(out.end(), bytes, bytes + image_bytes);
  if (channels > 1)
    for (int c = 0; c < channels; ++c) u16(static_cast<std::uint32_t>(bits));
  struct Entry {
    std::uint16_t tag, type;
    std::uint32_t count, value;
  };
  const std::uint16_t kShort = 3, kLong = 4;
  const std::vector<Entry> entries = {
      {256, kLong, 1, static_cast<std::uint32_t>(width)},
      {257, kLong, 1, static_cast<std::uint32_t>(height)},
      {258, kShort, static_cast<std::uint32_t>(channels), channels > 1 ? bits_offset : static_cast<std::uint32_t>(bits)},
      {259, kShort, 1, 1},                         // no compression
      {262, kShort, 1, channels == 3 ? 2u : 1u},   // RGB or BlackIsZero
      {273, kLong, 1, data_offset},                // strip offset
      {277, kShort, 1, static_cast<std::uint32_t>(channels)},
      {278, kLong, 1, static_cast<std::uint32_t>(height)},  // rows per strip
      {279, kLong, 1, image_bytes},                // strip byte count
      {284, kShort, 1, 1},                         // chunky
      {339, kShort, 1, static_cast<std::uint32_t>(sample_format)},
  };
  u16(static_cast<std::uint32_t>(entries.size()));
  for (const auto& e : entries) {
    u16(e.tag);
    u16(e.type);
    u32(e.count);
    if (e.type == kShort && e.count == 1) {
      u16(e.value);
      u16(0);
    } else {
      u32(e.value);
    }
  }
  u32(0);  // no next IFD
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(out.data()),
                                              static_cast<std::streamsize>(out.size()));
}

// the first `keep` bytes of `path`, as a damaged copy would be
inline void truncateFile(const std::string& path, std::size_t keep) {
  std::filesystem::resize_file(path, keep);
}

// a fresh, empty scratch folder per test
inline std::string freshDir(const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) / ("tangent_" + name);
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

}  // namespace tangent::testing
