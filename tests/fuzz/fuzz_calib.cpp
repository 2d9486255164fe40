// The calibration files (tangent/board, tangent/poses, tangent/handeye): no crash, a rejected
// file says why, and an accepted one survives write + read with the same text.
#include <cstdint>
#include <string>

#include "fuzz_roundtrip.hpp"
#include "tangent/calib/board.hpp"
#include "tangent/calib/handeye.hpp"
#include "tangent/calib/poses.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tangent::calib;
  fuzzRoundTrip(data, size, "/fuzz/board.yaml", parseBoardSpec, [](const BoardSpec& b) { return writeBoardSpec(b); });
  fuzzRoundTrip(data, size, "/fuzz/poses.yaml", parsePoses, writePoses);
  fuzzRoundTrip(data, size, "/fuzz/handeye.yaml", parseHandEye, writeHandEye);
  return 0;
}
