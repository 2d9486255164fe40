#pragma once
// Test file helpers: the shared robots beside the checkout, and scratch files.
#include <gtest/gtest.h>

#include <fstream>
#include <string>

namespace tangent::testing {

inline std::string shared(const std::string& rel) { return std::string(TANGENT_SOURCE_DIR) + "/../shared/" + rel; }

// writes `text` to a scratch file and returns its path
inline std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

}  // namespace tangent::testing
