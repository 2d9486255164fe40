// Any input: no crash, no sanitizer report, no exception; a valid file survives write + read.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tangent/perception/scene_description.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tangent::perception;
  const std::string text(reinterpret_cast<const char*>(data), size);
  // intrinsics files resolve under a folder that does not exist
  const auto r = parseSceneDescription(text, "/nonexistent-fuzz/scene.yaml");
  if (r.ok()) {
    const std::string written = writeSceneDescription(r.value());
    const auto again = parseSceneDescription(written, "/nonexistent-fuzz/scene.yaml");
    if (!again.ok() || writeSceneDescription(again.value()) != written) std::abort();
  } else if (r.errors().empty()) {
    std::abort();
  }
  return 0;
}
