#pragma once
// Camera intrinsics files: our own YAML (format: tangent/camera), OpenCV FileStorage YAML (as
// written by OpenCV's calibration sample) and ROS camera_info YAML (camera_calibration_parsers).
// Readers never throw; errors carry the 1-based line and column and the key.

#include <string>
#include <variant>

#include "tangent/calib/camera_model.hpp"

namespace tangent::calib {

struct FileError {
  std::string file;
  int line = 0;  // 1-based, 0 = unknown
  int column = 0;
  std::string key;
  std::string message;
  std::string str() const;  // "FILE:LINE:COLUMN: key: message"
};

enum class IntrinsicsFormat { kTangent, kOpenCv, kRosCameraInfo };

// Either the camera (T_base_camera identity unless the file has one) or the first problem found.
using CameraResult = std::variant<CameraModel, FileError>;

// Detects the format from the content.
CameraResult parseIntrinsics(const std::string& text, const std::string& filename);
CameraResult readIntrinsics(const std::string& path);

std::string writeIntrinsics(const CameraModel& camera, IntrinsicsFormat format);

}  // namespace tangent::calib
