#pragma once
// `tangent validate`: check any of our files against README.md#file-formats.
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::tools {

// Detects the file kind from its `format:` key (or the keys of an OpenCV / ROS intrinsics file),
// runs the matching reader plus the cross-file checks (referenced files exist) and returns every
// problem found. `kind` receives the detected format name.
Diagnostics validateFile(const std::string& path, std::string* kind);

}  // namespace tangent::tools
