// Any input: no crash, no sanitizer report, no exception; a valid file survives write + read.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "tangent/constraints.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto r = tangent::constraints::parseConstraintSet(text, "/fuzz/input.yaml");
  if (r.ok()) {
    // what we accept, we must be able to write and read back
    const std::string written = tangent::constraints::writeConstraintSet(r.value());
    const auto again = tangent::constraints::parseConstraintSet(written, "/fuzz/input.yaml");
    if (!again.ok() || tangent::constraints::writeConstraintSet(again.value()) != written) std::abort();
  } else if (r.errors().empty()) {
    std::abort();  // a failure must say why
  }
  return 0;
}
