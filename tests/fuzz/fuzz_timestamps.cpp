// parseTimestamps (a scene's timestamps.csv) on any input, for the cameras and frames of the
// sample scene (data/samples/scene, whose timestamps.csv is a seed; see fuzz_roundtrip.hpp for
// what must hold).
#include "tangent/perception/scene_description.hpp"
#include "fuzz_roundtrip.hpp"

namespace {
const tangent::perception::SceneDescription& scene() {
  static const tangent::perception::SceneDescription s = [] {
    tangent::perception::SceneDescription d;
    for (const char* name : {"left", "right", "top"}) {
      tangent::perception::SceneCamera c;
      c.model.name = name;
      d.cameras.push_back(c);
    }
    d.frames = {"000000", "000001"};
    return d;
  }();
  return s;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fuzzRoundTrip(
      data, size, "/nonexistent-fuzz/timestamps.csv",
      [](const std::string& text, const std::string& file) { return tangent::perception::parseTimestamps(text, file, scene()); },
      [](const std::vector<std::vector<double>>& stamps) {
        tangent::perception::SceneDescription s = scene();
        s.stamps_s = stamps;
        return tangent::perception::writeTimestamps(s);
      });
}
