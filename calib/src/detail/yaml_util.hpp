#pragma once
// Private to calib/src: the reading helpers of camera_io.cpp's style (calib must not link the
// constraints reader), shared by the board-spec and robot-poses readers. Errors are thrown as
// Failure inside a reader and turned into a FileError at its API boundary.

#include <yaml-cpp/yaml.h>

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "tangent/calib/camera_io.hpp"

namespace tangent::calib::detail {

struct Failure {
  YAML::Mark mark;
  std::string key;
  std::string message;
};

[[noreturn]] void fail(const YAML::Node& at, const std::string& key, const std::string& message);
YAML::Node need(const YAML::Node& map, const char* key);
double number(const YAML::Node& n, const std::string& key);
int positiveInt(const YAML::Node& n, const std::string& key);
std::vector<double> numbers(const YAML::Node& n, const std::string& key);
std::string scalar(const YAML::Node& n, const std::string& key);
// 4x4 rigid transform as 4 rows of 4 numbers; rotation orthonormal with det +1, last row 0 0 0 1
Eigen::Isometry3d transform(const YAML::Node& n, const std::string& key);
// `format:` must be `expected` and `version:` 1
void checkHeader(const YAML::Node& root, const std::string& expected);

// Loads text (refusing binary data and absurd nesting), runs `read` and converts every failure.
template <class T, class F>
std::variant<T, FileError> parseWith(const std::string& text, const std::string& filename, F read);

// shortest round-trip text for a double ("0" for -0)
std::string num(double v);
std::string matrixText(const Eigen::Matrix4d& T);
std::variant<std::string, FileError> readFile(const std::string& path);

// ---- implementation of the template
FileError toFileError(const std::string& filename, const Failure& f);
FileError toFileError(const std::string& filename, const YAML::Exception& e);
std::string precheck(const std::string& text);

template <class T, class F>
std::variant<T, FileError> parseWith(const std::string& text, const std::string& filename, F read) {
  try {
    if (const std::string why = precheck(text); !why.empty()) return FileError{filename, 0, 0, "", why};
    const YAML::Node root = YAML::Load(text);
    if (!root.IsMap()) return FileError{filename, 1, 1, "", "expected a YAML map"};
    return read(root);
  } catch (const Failure& f) {
    return toFileError(filename, f);
  } catch (const YAML::Exception& e) {
    return toFileError(filename, e);
  } catch (const std::exception& e) {
    return FileError{filename, 0, 0, "", std::string("cannot read: ") + e.what()};
  }
}

}  // namespace tangent::calib::detail
