// The ingest decoder (live/ingest.hpp) on any bytes: decodeHeader on the first 8, decodeFrameSet on
// the rest, for a scene of two 4x3 cameras (tests/live/testdata/ingest/*.bin are seeds). Whatever
// decodes must encode back to a message that decodes to the same frame set.
#include <cstdlib>
#include <cstring>

#include "tangent/live/ingest.hpp"

namespace {
const tangent::perception::SceneDescription& scene() {
  static const tangent::perception::SceneDescription s = [] {
    tangent::perception::SceneDescription d;
    for (const char* name : {"left", "right"}) {
      tangent::perception::SceneCamera c;
      c.model.name = name;
      c.model.width = 4;
      c.model.height = 3;
      d.cameras.push_back(c);
    }
    return d;
  }();
  return s;
}

bool same(const tangent::live::FrameSet& a, const tangent::live::FrameSet& b) {
  if (a.sequence != b.sequence || a.cameras.size() != b.cameras.size()) return false;
  for (std::size_t c = 0; c < a.cameras.size(); ++c) {
    const auto &x = a.cameras[c], &y = b.cameras[c];
    if (x.view.camera_index != y.view.camera_index || std::memcmp(&x.stamp_s, &y.stamp_s, sizeof(double)) != 0 ||
        x.view.depth.depth_m != y.view.depth.depth_m || x.view.mask.ids != y.view.mask.ids ||
        x.T_base_camera.has_value() != y.T_base_camera.has_value() || x.view.rgb.has_value() != y.view.rgb.has_value())
      return false;
    if (x.T_base_camera && x.T_base_camera->matrix() != y.T_base_camera->matrix()) return false;
    if (x.view.rgb && x.view.rgb->rgb != y.view.rgb->rgb) return false;
  }
  return true;
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace tangent::live;
  if (size < kIngestHeaderBytes) return 0;
  if (const auto length = decodeHeader(data, 1u << 20); !length.ok()) {
    if (length.message().empty()) std::abort();  // a refusal always says why
    return 0;
  }
  const auto decoded = decodeFrameSet(data + kIngestHeaderBytes, size - kIngestHeaderBytes, scene());
  if (!decoded.ok()) {
    if (decoded.message().empty()) std::abort();  // a refusal always says why
    return 0;
  }
  const auto again = encodeFrameSet(*decoded);
  const auto redecoded = decodeFrameSet(again.data() + kIngestHeaderBytes, again.size() - kIngestHeaderBytes, scene());
  if (!redecoded.ok() || !same(*decoded, *redecoded)) std::abort();
  return 0;
}
