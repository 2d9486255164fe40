// The calibration files (tangent/board, tangent/poses, tangent/handeye): no crash, a rejected
// file says why, and an accepted one survives write + read with the same text.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tangent/calib/board.hpp"
#include "tangent/calib/handeye.hpp"
#include "tangent/calib/poses.hpp"

namespace {
template <class T, class Parse, class Write>
void roundTrip(const std::string& text, const char* filename, Parse parse, Write write) {
  const auto r = parse(text, filename);
  if (const auto* value = std::get_if<T>(&r)) {
    const std::string written = write(*value);
    const auto again = parse(written, filename);
    const auto* back = std::get_if<T>(&again);
    if (!back || write(*back) != written) std::abort();
  } else if (std::get<tangent::calib::FileError>(r).message.empty()) {
    std::abort();
  }
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tangent::calib;
  const std::string text(reinterpret_cast<const char*>(data), size);
  roundTrip<BoardSpec>(text, "/fuzz/board.yaml", parseBoardSpec,
                       [](const BoardSpec& b) { return writeBoardSpec(b); });
  roundTrip<std::vector<RobotPose>>(text, "/fuzz/poses.yaml", parsePoses, writePoses);
  roundTrip<HandEyeCalibration>(text, "/fuzz/handeye.yaml", parseHandEye, writeHandEye);
  return 0;
}
