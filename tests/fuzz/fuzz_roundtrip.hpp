#pragma once
// Shared body of the reader fuzz targets: any input must be accepted or rejected with a reason,
// never crash or throw, and what is accepted must survive write + read byte-stably.
#include <cstdint>
#include <cstdlib>
#include <string>

template <class Parse, class Write>
int fuzzRoundTrip(const std::uint8_t* data, std::size_t size, const char* filename, Parse parse,
                  Write write) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto r = parse(text, filename);
  if (r.ok()) {
    const std::string written = write(r.value());
    const auto again = parse(written, filename);
    if (!again.ok() || write(again.value()) != written) std::abort();
  } else if (r.errors().empty()) {
    std::abort();  // a failure must say why
  }
  return 0;
}
