// parseRobotConfig on any input (see fuzz_roundtrip.hpp for what must hold).
#include "tangent/constraints.hpp"
#include "fuzz_roundtrip.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzzRoundTrip(data, size, "/fuzz/input.yaml", tangent::constraints::parseRobotConfig, tangent::constraints::writeRobotConfig);
}
