#pragma once
// gtest parameter names from corpus file names: "box_center_short.yaml" -> "box_center_short".
#include <cctype>
#include <string>

namespace tangent::testing {

inline std::string caseName(std::string file) {
  file = file.substr(0, file.find('.'));
  for (auto& ch : file)
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  return file;
}

}  // namespace tangent::testing
