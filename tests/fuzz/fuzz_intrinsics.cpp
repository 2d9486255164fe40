// Camera intrinsics files (tangent/camera, OpenCV FileStorage, ROS camera_info): no crash, and
// an accepted camera is valid and survives write + read in every format.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tangent/calib/camera_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tangent::calib;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto r = parseIntrinsics(text, "/fuzz/camera.yaml");
  if (const auto* cam = std::get_if<CameraModel>(&r)) {
    if (!cam->check().empty()) std::abort();
    for (auto f : {IntrinsicsFormat::kTangent, IntrinsicsFormat::kOpenCv, IntrinsicsFormat::kRosCameraInfo}) {
      const auto again = parseIntrinsics(writeIntrinsics(*cam, f), "/fuzz/camera.yaml");
      const auto* back = std::get_if<CameraModel>(&again);
      if (!back || back->K != cam->K || back->distortion != cam->distortion) std::abort();
    }
  } else if (std::get<FileError>(r).message.empty()) {
    std::abort();
  }
  return 0;
}
