// parseSceneDescription on any input (see fuzz_roundtrip.hpp for what must hold).
#include "tangent/perception/scene_description.hpp"
#include "fuzz_roundtrip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzzRoundTrip(data, size, "/nonexistent-fuzz/scene.yaml", tangent::perception::parseSceneDescription, tangent::perception::writeSceneDescription);
}
