#pragma once
// Helpers of the renderer tests (render_test.cpp, motion_test.cpp): a per-test temporary folder,
// whole-file reads and writes.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace tangent::render::test {

namespace fs = std::filesystem;

// a fresh folder per test, removed at the end
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("tangent_render_" + std::string(info->test_suite_name()) + "_" + info->name() + "_" +
             std::to_string(::getpid()));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  std::string operator/(const std::string& name) const { return (path_ / name).string(); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

inline std::string writeFile(const std::string& path, const std::string& text) {
  std::ofstream(path) << text;
  return path;
}

inline std::string readBytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// every file under root, relative to it, sorted
inline std::vector<std::string> filesUnder(const fs::path& root) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), root).string());
  std::sort(files.begin(), files.end());
  return files;
}

// the same files in both folders, byte for byte
inline void expectSameFolders(const fs::path& a, const fs::path& b) {
  const auto files = filesUnder(a);
  ASSERT_EQ(files, filesUnder(b));
  for (const auto& f : files) EXPECT_TRUE(readBytes(a / f) == readBytes(b / f)) << f << " differs";
}

}  // namespace tangent::render::test
