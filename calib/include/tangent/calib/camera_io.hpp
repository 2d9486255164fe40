#pragma once
// Camera intrinsics files: our own YAML (format: tangent/camera), OpenCV FileStorage YAML (as
// written by OpenCV's calibration sample) and ROS camera_info YAML (camera_calibration_parsers).
// Readers never throw; every problem is a tangent::Diagnostic with the file, the 1-based line
// and column and the key (e.g. "distortion.coeffs"), and a reader reports all it finds.

#include <string>

#include "tangent/calib/camera_model.hpp"
#include "tangent/core/diagnostic.hpp"

namespace tangent::calib {

enum class IntrinsicsFormat { kTangent, kOpenCv, kRosCameraInfo };

// The camera (T_base_camera identity unless the file has one), or every problem found. Detects
// the format from the content.
Result<CameraModel> parseIntrinsics(const std::string& text, const std::string& filename);
Result<CameraModel> readIntrinsics(const std::string& path);

std::string writeIntrinsics(const CameraModel& camera, IntrinsicsFormat format);

}  // namespace tangent::calib
