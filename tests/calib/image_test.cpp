#include "tangent/calib/image.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

namespace tangent::calib {
namespace {

using ::testing::HasSubstr;
namespace fs = std::filesystem;

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("tangent_calib_image_test_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(Image, PngRoundTripsGreyAndReadsColourAsGrey) {
  const fs::path dir = scratch("png");
  Image8 grey(5, 3, 1);
  for (std::size_t i = 0; i < grey.pixels.size(); ++i) grey.pixels[i] = static_cast<std::uint8_t>(i * 17);
  ASSERT_TRUE(writePng((dir / "g.png").string(), grey).empty());
  auto back = readGrayImage((dir / "g.png").string());
  ASSERT_TRUE(back) << back.message();
  EXPECT_EQ(back->pixels, grey.pixels);
  Image8 rgb(2, 1, 3);
  rgb.at(0, 0, 0) = 255;  // pure red
  ASSERT_TRUE(writePng((dir / "c.png").string(), rgb).empty());
  auto red = readGrayImage((dir / "c.png").string());
  ASSERT_TRUE(red) << red.message();
  EXPECT_EQ(red->at(0, 0), 76);  // 0.299 * 255, OpenCV's grey
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().extension(), ".png");  // no temp files left
}

TEST(Image, FailuresNameTheFile) {
  const fs::path dir = scratch("fail");
  const Diagnostics not_written = writePng((dir / "missing" / "x.png").string(), Image8(2, 2, 1));
  ASSERT_EQ(not_written.size(), 1u);
  EXPECT_THAT(not_written[0].str(), HasSubstr("x.png:0:0: folder does not exist"));
  EXPECT_THAT(joinDiagnostics(writePng((dir / "e.png").string(), Image8())), HasSubstr("e.png:0:0: empty image"));
  EXPECT_FALSE(fs::exists(dir / "missing"));
  std::ofstream(dir / "bad.png") << "not a png";
  auto bad = readGrayImage((dir / "bad.png").string());
  ASSERT_FALSE(bad);
  EXPECT_THAT(bad.error().str(), HasSubstr("bad.png:0:0: cannot decode image"));
  auto none = readGrayImage((dir / "none.png").string());
  ASSERT_FALSE(none);
  EXPECT_THAT(none.error().str(), HasSubstr("none.png:0:0: image not found"));
}

TEST(Image, ListsImagesSortedAndRefusesEmptyFolders) {
  const fs::path dir = scratch("list");
  auto empty = listImages(dir.string());
  ASSERT_FALSE(empty);
  EXPECT_EQ(empty.error().file, dir.string());
  EXPECT_THAT(empty.error().message, HasSubstr("no images"));
  for (const char* n : {"b.PNG", "a.jpg", "notes.txt"}) std::ofstream(dir / n) << "x";
  auto list = listImages(dir.string());
  ASSERT_TRUE(list) << list.message();
  const auto& files = *list;
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(fs::path(files[0]).filename(), "a.jpg");
  EXPECT_EQ(fs::path(files[1]).filename(), "b.PNG");
  const auto nope = listImages((dir / "nope").string());
  ASSERT_FALSE(nope);
  EXPECT_THAT(nope.error().str(), HasSubstr("nope:0:0: image folder not found"));
}

TEST(Image, TextIsReplacedWhole) {
  const fs::path dir = scratch("text");
  ASSERT_TRUE(writeTextAtomic((dir / "t.yaml").string(), "one\n").empty());
  ASSERT_TRUE(writeTextAtomic((dir / "t.yaml").string(), "two\n").empty());
  std::ifstream in(dir / "t.yaml");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(s, "two\n");
}

}  // namespace
}  // namespace tangent::calib
