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
  if (r.ok()) {
    const CameraModel& cam = r.value();
    if (!cam.check().empty()) std::abort();
    for (auto f : {IntrinsicsFormat::kTangent, IntrinsicsFormat::kOpenCv, IntrinsicsFormat::kRosCameraInfo}) {
      const auto again = parseIntrinsics(writeIntrinsics(cam, f), "/fuzz/camera.yaml");
      if (!again.ok() || again.value().K != cam.K || again.value().distortion != cam.distortion) std::abort();
    }
  } else if (r.errors().empty() || r.error().message.empty()) {
    std::abort();  // a failure must say why
  }
  return 0;
}
