#include "tangent/perception/images.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "image_files.hpp"

namespace tangent::perception {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using tangent::testing::freshDir;
using tangent::testing::PngSpec;
using tangent::testing::writeGreyPng;
using tangent::testing::writePng;
using tangent::testing::writeTiff;

std::string testDir() { return freshDir(::testing::UnitTest::GetInstance()->current_test_info()->name()); }

// the one diagnostic of a failed read, checked to name `file`
Diagnostic onlyError(const Diagnostics& errors, const std::string& file) {
  EXPECT_EQ(errors.size(), 1u) << joinDiagnostics(errors);
  if (errors.empty()) return {};
  EXPECT_EQ(errors[0].file, file) << errors[0].str();
  return errors[0];
}

// a palette where no index equals its colour and two indices share one colour, so only the
// indices themselves can give back the ids
std::vector<png_color> awkwardPalette(int entries) {
  std::vector<png_color> palette(entries);
  for (int i = 0; i < entries; ++i)
    palette[i] = {static_cast<png_byte>(255 - i), static_cast<png_byte>((i * 37 + 11) % 256),
                  static_cast<png_byte>(i ^ 0x5a)};
  if (entries > 7) palette[7] = palette[3];
  return palette;
}

std::vector<std::uint16_t> pattern(int width, int height, int modulo) {
  std::vector<std::uint16_t> v(static_cast<std::size_t>(width) * height);
  for (int y = 0; y < height; ++y)
    for (int x = 0; x < width; ++x) v[static_cast<std::size_t>(y) * width + x] = static_cast<std::uint16_t>((x * 7 + y * 3) % modulo);
  return v;
}

// ---- depth

TEST(Images, Uint16DepthIsValueTimesScale) {
  const std::string dir = testDir();
  const std::vector<std::uint16_t> values = {0, 1, 2, 999, 1000, 1234, 40000, 65535};
  writeGreyPng(dir + "/depth.png", 4, 2, 16, values);
  for (double scale : {0.001, 0.0001, 1.0, 1.0 / 5000}) {
    const auto d = readDepthImage(dir + "/depth.png", scale);
    ASSERT_TRUE(d.ok()) << d.message();
    ASSERT_EQ(d->width, 4);
    ASSERT_EQ(d->height, 2);
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double expected_m = values[i] * scale;
      EXPECT_NEAR(d->depth_m[i], expected_m, 1e-7 * expected_m) << "value " << values[i] << " scale " << scale;
    }
    EXPECT_EQ(d->at(1, 0), static_cast<float>(1 * scale));
    EXPECT_EQ(d->at(3, 1), static_cast<float>(65535 * scale));
  }
}

TEST(Images, FloatTiffIsMetresAndInvalidBecomesZero) {
  const std::string dir = testDir();
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const std::vector<float> values = {1.25f, nan, inf, -inf, -0.5f, 0.0f, 0.0035f, 7.0f};
  writeTiff(dir + "/depth.tif", 4, 2, 1, 32, 3, values.data());
  const auto d = readDepthImage(dir + "/depth.tif", 1000.0);  // the scale is ignored for metres
  ASSERT_TRUE(d.ok()) << d.message();
  ASSERT_EQ(d->width, 4);
  ASSERT_EQ(d->height, 2);
  const std::vector<float> expected = {1.25f, 0, 0, 0, 0, 0, 0.0035f, 7.0f};
  EXPECT_EQ(d->depth_m, expected);
}

TEST(Images, Uint16TiffDepthIsScaled) {
  const std::string dir = testDir();
  const std::vector<std::uint16_t> values = {0, 100, 5000, 65535};
  writeTiff(dir + "/depth.tif", 2, 2, 1, 16, 1, values.data());
  const auto d = readDepthImage(dir + "/depth.tif", 0.0001);
  ASSERT_TRUE(d.ok()) << d.message();
  EXPECT_EQ(d->depth_m, (std::vector<float>{0.0f, 0.01f, 0.5f, static_cast<float>(65535 * 0.0001)}));
}

TEST(Images, DepthRefusesEightBitAndColour) {
  const std::string dir = testDir();
  writeGreyPng(dir + "/grey8.png", 3, 2, 8, {1, 2, 3, 4, 5, 6});
  PngSpec rgb;
  rgb.width = 2;
  rgb.height = 1;
  rgb.color_type = PNG_COLOR_TYPE_RGB;
  rgb.samples = {1, 2, 3, 4, 5, 6};
  writePng(dir + "/rgb.png", rgb);
  const std::vector<float> rgb_float(2 * 2 * 3, 1.0f);
  writeTiff(dir + "/rgb.tif", 2, 2, 3, 32, 3, rgb_float.data());

  struct Case {
    std::string file, found;
  };
  for (const Case& c : {Case{"grey8.png", "is a 8-bit grey PNG"}, Case{"rgb.png", "is a 8-bit RGB PNG"},
                        Case{"rgb.tif", "32-bit float, 3-channel image"}}) {
    const auto d = readDepthImage(dir + "/" + c.file, 0.001);
    ASSERT_FALSE(d.ok()) << c.file;
    const Diagnostic e = onlyError(d.errors(), dir + "/" + c.file);
    EXPECT_THAT(e.message, HasSubstr(c.found));
    EXPECT_THAT(e.message, HasSubstr("depth must be a 16-bit grey PNG"));
  }
}

TEST(Images, DepthScaleMustBePositiveAndFinite) {
  const std::string dir = testDir();
  writeGreyPng(dir + "/depth.png", 1, 1, 16, {7});
  for (double scale : {0.0, -0.001, std::nan("")}) {
    const auto d = readDepthImage(dir + "/depth.png", scale);
    ASSERT_FALSE(d.ok()) << scale;
    EXPECT_THAT(onlyError(d.errors(), dir + "/depth.png").message, HasSubstr("depth scale must be a finite number > 0"));
  }
}

// ---- id maps

TEST(Images, PaletteIndexIsTheIdNotTheColour) {
  const std::string dir = testDir();
  PngSpec s;
  s.width = 13;
  s.height = 5;
  s.color_type = PNG_COLOR_TYPE_PALETTE;
  s.palette = awkwardPalette(12);
  s.samples = pattern(s.width, s.height, 12);
  writePng(dir + "/mask.png", s);
  const auto m = readInstanceMask(dir + "/mask.png");
  ASSERT_TRUE(m.ok()) << m.message();
  ASSERT_EQ(m->width, 13);
  ASSERT_EQ(m->height, 5);
  EXPECT_EQ(m->ids, std::vector<std::uint32_t>(s.samples.begin(), s.samples.end()));
  EXPECT_EQ(m->at(1, 0), 7u);  // index 7 shares its colour with index 3
}

TEST(Images, InterlacedFourBitPaletteKeepsIndices) {
  const std::string dir = testDir();
  PngSpec s;
  s.width = 11;
  s.height = 9;
  s.bit_depth = 4;
  s.color_type = PNG_COLOR_TYPE_PALETTE;
  s.interlaced = true;
  s.palette = awkwardPalette(16);
  s.samples = pattern(s.width, s.height, 16);
  writePng(dir + "/mask.png", s);
  const auto m = readInstanceMask(dir + "/mask.png");
  ASSERT_TRUE(m.ok()) << m.message();
  EXPECT_EQ(m->ids, std::vector<std::uint32_t>(s.samples.begin(), s.samples.end()));
}

TEST(Images, GreyIdMapsOfEightAndSixteenBits) {
  const std::string dir = testDir();
  writeGreyPng(dir + "/ids8.png", 3, 1, 8, {0, 4, 255});
  writeGreyPng(dir + "/ids16.png", 4, 1, 16, {0, 300, 1000, 65535});
  const auto m8 = readInstanceMask(dir + "/ids8.png");
  ASSERT_TRUE(m8.ok()) << m8.message();
  EXPECT_EQ(m8->ids, (std::vector<std::uint32_t>{0, 4, 255}));
  const auto m16 = readInstanceMask(dir + "/ids16.png");
  ASSERT_TRUE(m16.ok()) << m16.message();
  EXPECT_EQ(m16->ids, (std::vector<std::uint32_t>{0, 300, 1000, 65535}));
}

TEST(Images, ColourMaskIsRefused) {
  const std::string dir = testDir();
  PngSpec s;
  s.width = 1;
  s.height = 1;
  s.color_type = PNG_COLOR_TYPE_RGB_ALPHA;
  s.samples = {10, 20, 30, 255};
  writePng(dir + "/mask.png", s);
  const auto m = readInstanceMask(dir + "/mask.png");
  ASSERT_FALSE(m.ok());
  const Diagnostic e = onlyError(m.errors(), dir + "/mask.png");
  EXPECT_THAT(e.message, HasSubstr("is a 8-bit RGBA PNG"));
  EXPECT_THAT(e.message, HasSubstr("palette PNG (index = id)"));
}

// ---- per-object binaries

TEST(Images, MergesZeroOneAndZeroTwoFiftyFiveBinaries) {
  const std::string dir = testDir();
  // 4x2; object 3 (0/1) covers the left half, 9 (0/255) the top row, 12 (1-bit) pixel (3, 1)
  writeGreyPng(dir + "/3.png", 4, 2, 8, {1, 1, 0, 0, 1, 1, 0, 0});
  writeGreyPng(dir + "/9.png", 4, 2, 8, {255, 255, 255, 255, 0, 0, 0, 0});
  writeGreyPng(dir + "/12.png", 4, 2, 1, {0, 0, 0, 0, 0, 0, 0, 1});
  std::size_t overlaps = 99;
  const auto m = mergeBinaryMasks({{3, dir + "/3.png"}, {9, dir + "/9.png"}, {12, dir + "/12.png"}}, &overlaps);
  ASSERT_TRUE(m.ok()) << m.message();
  EXPECT_EQ(m->ids, (std::vector<std::uint32_t>{3, 3, 9, 9, 3, 3, 0, 12}));
  EXPECT_EQ(overlaps, 2u);  // (0,0) and (1,0) stay with 3, the first listed
}

TEST(Images, MergeReportsSizeMismatchZeroIdAndDuplicates) {
  const std::string dir = testDir();
  writeGreyPng(dir + "/1.png", 4, 2, 8, std::vector<std::uint16_t>(8, 1));
  writeGreyPng(dir + "/2.png", 3, 2, 8, std::vector<std::uint16_t>(6, 1));
  const auto size = mergeBinaryMasks({{1, dir + "/1.png"}, {2, dir + "/2.png"}});
  ASSERT_FALSE(size.ok());
  EXPECT_THAT(onlyError(size.errors(), dir + "/2.png").message, HasSubstr("is 3x2 but " + dir + "/1.png is 4x2"));

  const auto zero = mergeBinaryMasks({{0, dir + "/1.png"}});
  ASSERT_FALSE(zero.ok());
  EXPECT_THAT(onlyError(zero.errors(), dir + "/1.png").message, HasSubstr("0 is the background"));

  const auto twice = mergeBinaryMasks({{5, dir + "/1.png"}, {5, dir + "/2.png"}});
  ASSERT_FALSE(twice.ok());
  EXPECT_THAT(onlyError(twice.errors(), dir + "/2.png").message, HasSubstr("object id 5 already has a mask"));

  const auto none = mergeBinaryMasks({});
  ASSERT_FALSE(none.ok());
  EXPECT_THAT(none.errors()[0].message, HasSubstr("no per-object masks"));
}

// ---- colour

TEST(Images, ColourIsReturnedInRgbOrder) {
  const std::string dir = testDir();
  PngSpec rgb;
  rgb.width = 2;
  rgb.height = 1;
  rgb.color_type = PNG_COLOR_TYPE_RGB;
  rgb.samples = {10, 20, 30, 200, 100, 50};
  writePng(dir + "/rgb.png", rgb);
  const auto c = readRgbImage(dir + "/rgb.png");
  ASSERT_TRUE(c.ok()) << c.message();
  EXPECT_EQ(c->width, 2);
  EXPECT_EQ(c->rgb, (std::vector<std::uint8_t>{10, 20, 30, 200, 100, 50}));

  // a palette image as colour: the palette's colours, not the indices
  PngSpec pal;
  pal.width = 2;
  pal.height = 1;
  pal.color_type = PNG_COLOR_TYPE_PALETTE;
  pal.palette = awkwardPalette(4);
  pal.samples = {2, 0};
  writePng(dir + "/pal.png", pal);
  const auto p = readRgbImage(dir + "/pal.png");
  ASSERT_TRUE(p.ok()) << p.message();
  EXPECT_EQ(p->rgb, (std::vector<std::uint8_t>{pal.palette[2].red, pal.palette[2].green, pal.palette[2].blue,
                                               pal.palette[0].red, pal.palette[0].green, pal.palette[0].blue}));
}

// ---- damaged input, one message per reader naming the file

TEST(Images, MissingFileIsNamed) {
  const std::string dir = testDir();
  const std::string path = dir + "/nothing.png";
  const auto d = readDepthImage(path, 0.001);
  const auto m = readInstanceMask(path);
  const auto c = readRgbImage(path);
  const auto s = readImageSize(path);
  for (const Diagnostics* errors : {&d.errors(), &m.errors(), &c.errors(), &s.errors()})
    EXPECT_THAT(onlyError(*errors, path).message, HasSubstr("missing file"));
}

TEST(Images, TruncatedPngIsCorrupt) {
  const std::string dir = testDir();
  writeGreyPng(dir + "/depth.png", 32, 24, 16, pattern(32, 24, 60000));
  writeGreyPng(dir + "/mask.png", 32, 24, 8, pattern(32, 24, 5));
  PngSpec rgb;
  rgb.width = 32;
  rgb.height = 24;
  rgb.color_type = PNG_COLOR_TYPE_RGB;
  rgb.samples = pattern(32 * 3, 24, 250);
  writePng(dir + "/rgb.png", rgb);
  for (const char* f : {"depth.png", "mask.png", "rgb.png"})
    tangent::testing::truncateFile(dir + "/" + f, fs::file_size(dir + "/" + f) / 2);

  EXPECT_THAT(onlyError(readDepthImage(dir + "/depth.png", 0.001).errors(), dir + "/depth.png").message,
              HasSubstr("corrupt or truncated PNG"));
  EXPECT_THAT(onlyError(readInstanceMask(dir + "/mask.png").errors(), dir + "/mask.png").message,
              HasSubstr("corrupt or truncated PNG"));
  EXPECT_THAT(onlyError(readRgbImage(dir + "/rgb.png").errors(), dir + "/rgb.png").message,
              HasSubstr("cannot decode image"));
}

TEST(Images, CutAfterTheImageDataIsStillCorrupt) {
  const std::string dir = testDir();
  writeGreyPng(dir + "/mask.png", 8, 8, 8, pattern(8, 8, 3));
  // IEND is the last 12 bytes; without it the file was cut while being written
  tangent::testing::truncateFile(dir + "/mask.png", fs::file_size(dir + "/mask.png") - 12);
  EXPECT_THAT(onlyError(readInstanceMask(dir + "/mask.png").errors(), dir + "/mask.png").message,
              HasSubstr("corrupt or truncated PNG"));
}

TEST(Images, GarbageIsNotAnImage) {
  const std::string dir = testDir();
  std::ofstream(dir + "/depth.tif") << "this is not a TIFF";
  EXPECT_THAT(onlyError(readDepthImage(dir + "/depth.tif", 0.001).errors(), dir + "/depth.tif").message,
              HasSubstr("cannot decode image"));
  // a broken PNG header (valid signature, then junk)
  std::ofstream(dir + "/mask.png", std::ios::binary) << std::string("\x89PNG\r\n\x1a\n", 8) << "junkjunkjunkjunk";
  EXPECT_THAT(onlyError(readInstanceMask(dir + "/mask.png").errors(), dir + "/mask.png").message,
              HasSubstr("corrupt PNG"));
}

TEST(Images, ImageSizeFromHeaderOrDecoding) {
  const std::string dir = testDir();
  writeGreyPng(dir + "/a.png", 7, 3, 16, std::vector<std::uint16_t>(21, 1));
  const std::vector<float> pixels(5 * 4, 1.0f);
  writeTiff(dir + "/b.tif", 5, 4, 1, 32, 3, pixels.data());
  const auto a = readImageSize(dir + "/a.png");
  ASSERT_TRUE(a.ok()) << a.message();
  EXPECT_EQ(a->width, 7);
  EXPECT_EQ(a->height, 3);
  const auto b = readImageSize(dir + "/b.tif");
  ASSERT_TRUE(b.ok()) << b.message();
  EXPECT_EQ(b->width, 5);
  EXPECT_EQ(b->height, 4);
}

// ---- loadView over a scene folder

constexpr int kW = 8, kH = 6;

SceneDescription folderScene(const std::string& root) {
  SceneDescription scene;
  scene.root_dir = root;
  SceneCamera cam;
  cam.model.name = "left";
  cam.model.width = kW;
  cam.model.height = kH;
  cam.model.K << 10, 0, 3.5, 0, 10, 2.5, 0, 0, 1;
  cam.depth_scale_m = 0.0001;
  scene.cameras.push_back(cam);
  scene.frames = {"000000"};
  return scene;
}

std::vector<std::uint16_t> depthValues() {
  std::vector<std::uint16_t> v(kW * kH);
  for (int i = 0; i < kW * kH; ++i) v[i] = static_cast<std::uint16_t>(10000 + 10 * i);
  return v;
}

// object `id` covers the pixels with (x + y) % 4 == id % 4
std::vector<std::uint16_t> binaryOf(std::uint32_t id, std::uint16_t on) {
  std::vector<std::uint16_t> v(kW * kH, 0);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      if (static_cast<std::uint32_t>((x + y) % 4) == id % 4) v[y * kW + x] = on;
  return v;
}

void expectDepth(const View& view) {
  const auto values = depthValues();
  ASSERT_EQ(view.depth.depth_m.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) EXPECT_NEAR(view.depth.depth_m[i], values[i] * 0.0001, 1e-6);
}

TEST(LoadView, PaletteIdMapWithColour) {
  const std::string root = testDir();
  writeGreyPng(root + "/left/depth/000000.png", kW, kH, 16, depthValues());
  PngSpec mask;
  mask.width = kW;
  mask.height = kH;
  mask.color_type = PNG_COLOR_TYPE_PALETTE;
  mask.palette = awkwardPalette(9);
  mask.samples = pattern(kW, kH, 9);
  writePng(root + "/left/masks/000000.png", mask);
  PngSpec rgb;
  rgb.width = kW;
  rgb.height = kH;
  rgb.color_type = PNG_COLOR_TYPE_RGB;
  rgb.samples = pattern(kW * 3, kH, 256);
  writePng(root + "/left/rgb/000000.png", rgb);

  const auto v = loadView(folderScene(root), 0, "000000");
  ASSERT_TRUE(v.ok()) << v.message();
  expectDepth(*v);
  EXPECT_EQ(v->mask.ids, std::vector<std::uint32_t>(mask.samples.begin(), mask.samples.end()));
  ASSERT_TRUE(v->rgb.has_value());
  EXPECT_EQ(v->rgb->rgb, std::vector<std::uint8_t>(rgb.samples.begin(), rgb.samples.end()));
  EXPECT_EQ(v->depth_path, root + "/left/depth/000000.png");
  EXPECT_EQ(v->mask_path, root + "/left/masks/000000.png");
  EXPECT_EQ(v->rgb_path, root + "/left/rgb/000000.png");
}

TEST(LoadView, PerObjectFilesWithZeroPaddedIds) {
  const std::string root = testDir();
  writeGreyPng(root + "/left/depth/000000.png", kW, kH, 16, depthValues());
  writeGreyPng(root + "/left/masks/000000/003.png", kW, kH, 8, binaryOf(3, 1));
  writeGreyPng(root + "/left/masks/000000/0010.png", kW, kH, 8, binaryOf(10, 255));
  std::ofstream(root + "/left/masks/000000/notes.txt") << "not a mask";  // other files are ignored

  const auto v = loadView(folderScene(root), 0, "000000");
  ASSERT_TRUE(v.ok()) << v.message();
  expectDepth(*v);
  const auto three = binaryOf(3, 1), ten = binaryOf(10, 1);
  for (int i = 0; i < kW * kH; ++i) EXPECT_EQ(v->mask.ids[i], three[i] ? 3u : ten[i] ? 10u : 0u) << i;
  EXPECT_EQ(v->mask_files, (std::vector<std::string>{root + "/left/masks/000000/003.png",
                                                     root + "/left/masks/000000/0010.png"}));
  EXPECT_FALSE(v->rgb.has_value());
}

TEST(LoadView, Sam2ObjectFolders) {
  const std::string root = testDir();
  writeGreyPng(root + "/left/depth/00005.png", kW, kH, 16, depthValues());
  writeGreyPng(root + "/left/masks/001/00005.png", kW, kH, 8, binaryOf(1, 255));
  writeGreyPng(root + "/left/masks/002/00005.png", kW, kH, 8, binaryOf(2, 1));
  writeGreyPng(root + "/left/masks/002/00006.png", kW, kH, 8, binaryOf(1, 1));  // another frame
  fs::create_directories(root + "/left/masks/007");  // object 7 not in this frame

  const auto v = loadView(folderScene(root), 0, "00005");
  ASSERT_TRUE(v.ok()) << v.message();
  const auto one = binaryOf(1, 1), two = binaryOf(2, 1);
  for (int i = 0; i < kW * kH; ++i) EXPECT_EQ(v->mask.ids[i], one[i] ? 1u : two[i] ? 2u : 0u) << i;
  EXPECT_EQ(v->mask_path, root + "/left/masks");
}

TEST(LoadView, FloatTiffDepth) {
  const std::string root = testDir();
  std::vector<float> metres(kW * kH, 0.75f);
  metres[5] = std::numeric_limits<float>::quiet_NaN();
  writeTiff(root + "/left/depth/000000.tif", kW, kH, 1, 32, 3, metres.data());
  writeGreyPng(root + "/left/masks/000000.png", kW, kH, 16, pattern(kW, kH, 3));
  const auto v = loadView(folderScene(root), 0, "000000");
  ASSERT_TRUE(v.ok()) << v.message();
  EXPECT_EQ(v->depth_path, root + "/left/depth/000000.tif");
  EXPECT_EQ(v->depth.depth_m[5], 0.0f);
  EXPECT_EQ(v->depth.depth_m[6], 0.75f);
}

TEST(LoadView, MissingDepthAndMaskAreBothReported) {
  const std::string root = testDir();
  fs::create_directories(root + "/left");
  const auto v = loadView(folderScene(root), 0, "000000");
  ASSERT_FALSE(v.ok());
  ASSERT_EQ(v.errors().size(), 2u) << v.message();
  EXPECT_EQ(v.errors()[0].file, root + "/left/depth/000000.png");
  EXPECT_THAT(v.errors()[0].message, HasSubstr("missing depth image"));
  EXPECT_EQ(v.errors()[1].file, root + "/left/masks/000000.png");
  EXPECT_THAT(v.errors()[1].message, HasSubstr("missing instance mask"));
}

TEST(LoadView, MaskSizeMustMatchDepth) {
  const std::string root = testDir();
  writeGreyPng(root + "/left/depth/000000.png", kW, kH, 16, depthValues());
  writeGreyPng(root + "/left/masks/000000.png", 4, 3, 8, std::vector<std::uint16_t>(12, 1));
  const auto v = loadView(folderScene(root), 0, "000000");
  ASSERT_FALSE(v.ok());
  const Diagnostic e = onlyError(v.errors(), root + "/left/masks/000000.png");
  EXPECT_THAT(e.message, HasSubstr("mask is 4x3 but the depth image " + root + "/left/depth/000000.png is 8x6"));
}

TEST(LoadView, DepthSizeMustMatchCamera) {
  const std::string root = testDir();
  writeGreyPng(root + "/left/depth/000000.png", 4, 3, 16, std::vector<std::uint16_t>(12, 1));
  writeGreyPng(root + "/left/masks/000000.png", 4, 3, 8, std::vector<std::uint16_t>(12, 1));
  const auto v = loadView(folderScene(root), 0, "000000");
  ASSERT_FALSE(v.ok());
  ASSERT_EQ(v.errors().size(), 2u) << v.message();
  EXPECT_EQ(v.errors()[0].file, root + "/left/depth/000000.png");
  EXPECT_THAT(v.errors()[0].message, HasSubstr("depth image is 4x3 but camera 'left' is 8x6"));
  EXPECT_EQ(v.errors()[1].file, root + "/left/masks/000000.png");
  EXPECT_THAT(v.errors()[1].message, HasSubstr("mask is 4x3 but camera 'left' is 8x6"));
}

TEST(LoadView, ColourSizeMustMatchCamera) {
  const std::string root = testDir();
  writeGreyPng(root + "/left/depth/000000.png", kW, kH, 16, depthValues());
  writeGreyPng(root + "/left/masks/000000.png", kW, kH, 8, pattern(kW, kH, 3));
  writeGreyPng(root + "/left/rgb/000000.png", 2 * kW, 2 * kH, 8, std::vector<std::uint16_t>(4 * kW * kH, 9));
  const auto v = loadView(folderScene(root), 0, "000000");
  ASSERT_FALSE(v.ok());
  EXPECT_THAT(onlyError(v.errors(), root + "/left/rgb/000000.png").message, HasSubstr("colour image is 16x12"));
}

TEST(LoadView, EightBitDepthAndCorruptMaskAreNamed) {
  const std::string root = testDir();
  writeGreyPng(root + "/left/depth/000000.png", kW, kH, 8, std::vector<std::uint16_t>(kW * kH, 1));
  writeGreyPng(root + "/left/masks/000000.png", kW, kH, 8, pattern(kW, kH, 3));
  tangent::testing::truncateFile(root + "/left/masks/000000.png", 40);
  const auto v = loadView(folderScene(root), 0, "000000");
  ASSERT_FALSE(v.ok());
  ASSERT_EQ(v.errors().size(), 2u) << v.message();
  EXPECT_EQ(v.errors()[0].file, root + "/left/depth/000000.png");
  EXPECT_THAT(v.errors()[0].message, HasSubstr("8-bit grey PNG"));
  EXPECT_EQ(v.errors()[1].file, root + "/left/masks/000000.png");
  EXPECT_THAT(v.errors()[1].message, HasSubstr("corrupt"));
}

TEST(LoadView, PerObjectNamesMustBeIds) {
  const std::string root = testDir();
  writeGreyPng(root + "/left/depth/000000.png", kW, kH, 16, depthValues());
  writeGreyPng(root + "/left/masks/000000/apple.png", kW, kH, 8, binaryOf(1, 1));
  const auto v = loadView(folderScene(root), 0, "000000");
  ASSERT_FALSE(v.ok());
  EXPECT_THAT(onlyError(v.errors(), root + "/left/masks/000000/apple.png").message,
              HasSubstr("named by the object id"));
}

TEST(LoadView, ZeroPaddedDuplicateIdIsReported) {
  const std::string root = testDir();
  writeGreyPng(root + "/left/depth/000000.png", kW, kH, 16, depthValues());
  writeGreyPng(root + "/left/masks/000000/7.png", kW, kH, 8, binaryOf(7, 1));
  writeGreyPng(root + "/left/masks/000000/007.png", kW, kH, 8, binaryOf(7, 1));
  const auto v = loadView(folderScene(root), 0, "000000");
  ASSERT_FALSE(v.ok());
  ASSERT_EQ(v.errors().size(), 1u) << v.message();
  EXPECT_THAT(v.errors()[0].message, HasSubstr("object id 7 already has a mask"));
}

TEST(LoadView, Sam2FoldersWithoutTheFrame) {
  const std::string root = testDir();
  writeGreyPng(root + "/left/depth/000000.png", kW, kH, 16, depthValues());
  writeGreyPng(root + "/left/masks/001/000001.png", kW, kH, 8, binaryOf(1, 1));
  const auto v = loadView(folderScene(root), 0, "000000");
  ASSERT_FALSE(v.ok());
  EXPECT_THAT(onlyError(v.errors(), root + "/left/masks/000000.png").message,
              HasSubstr("no per-object folder masks/<id>/ holds 000000.png"));
}

TEST(LoadView, BadCameraIndexAndFrameName) {
  const std::string root = testDir();
  const auto index = loadView(folderScene(root), 3, "000000");
  ASSERT_FALSE(index.ok());
  EXPECT_THAT(index.errors()[0].message, HasSubstr("camera index 3 is out of range (the scene has 1 cameras)"));
  const auto frame = loadView(folderScene(root), 0, "../000000");
  ASSERT_FALSE(frame.ok());
  EXPECT_THAT(frame.errors()[0].message, HasSubstr("must be a plain file name"));
}

}  // namespace
}  // namespace tangent::perception
