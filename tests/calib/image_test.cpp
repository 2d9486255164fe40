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
  ASSERT_EQ(writePng((dir / "g.png").string(), grey), "");
  auto back = readGrayImage((dir / "g.png").string());
  ASSERT_TRUE(std::holds_alternative<Image8>(back));
  EXPECT_EQ(std::get<Image8>(back).pixels, grey.pixels);
  Image8 rgb(2, 1, 3);
  rgb.at(0, 0, 0) = 255;  // pure red
  ASSERT_EQ(writePng((dir / "c.png").string(), rgb), "");
  auto red = readGrayImage((dir / "c.png").string());
  ASSERT_TRUE(std::holds_alternative<Image8>(red));
  EXPECT_EQ(std::get<Image8>(red).at(0, 0), 76);  // 0.299 * 255, OpenCV's grey
  for (const auto& e : fs::directory_iterator(dir)) EXPECT_EQ(e.path().extension(), ".png");  // no temp files left
}

TEST(Image, FailuresNameTheFile) {
  const fs::path dir = scratch("fail");
  EXPECT_THAT(writePng((dir / "missing" / "x.png").string(), Image8(2, 2, 1)), HasSubstr("folder does not exist"));
  EXPECT_FALSE(fs::exists(dir / "missing"));
  std::ofstream(dir / "bad.png") << "not a png";
  auto bad = readGrayImage((dir / "bad.png").string());
  ASSERT_TRUE(std::holds_alternative<FileError>(bad));
  EXPECT_THAT(std::get<FileError>(bad).str(), HasSubstr("bad.png:0:0: cannot decode image"));
  auto none = readGrayImage((dir / "none.png").string());
  ASSERT_TRUE(std::holds_alternative<FileError>(none));
  EXPECT_THAT(std::get<FileError>(none).str(), HasSubstr("none.png:0:0: image not found"));
}

TEST(Image, ListsImagesSortedAndRefusesEmptyFolders) {
  const fs::path dir = scratch("list");
  auto empty = listImages(dir.string());
  ASSERT_TRUE(std::holds_alternative<FileError>(empty));
  EXPECT_THAT(std::get<FileError>(empty).message, HasSubstr("no images"));
  for (const char* n : {"b.PNG", "a.jpg", "notes.txt"}) std::ofstream(dir / n) << "x";
  auto list = listImages(dir.string());
  ASSERT_TRUE(std::holds_alternative<std::vector<std::string>>(list));
  const auto& files = std::get<std::vector<std::string>>(list);
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(fs::path(files[0]).filename(), "a.jpg");
  EXPECT_EQ(fs::path(files[1]).filename(), "b.PNG");
  EXPECT_TRUE(std::holds_alternative<FileError>(listImages((dir / "nope").string())));
}

TEST(Image, TextIsReplacedWhole) {
  const fs::path dir = scratch("text");
  ASSERT_EQ(writeTextAtomic((dir / "t.yaml").string(), "one\n"), "");
  ASSERT_EQ(writeTextAtomic((dir / "t.yaml").string(), "two\n"), "");
  std::ifstream in(dir / "t.yaml");
  std::string s((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(s, "two\n");
}

}  // namespace
}  // namespace tangent::calib
