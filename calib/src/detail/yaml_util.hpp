#pragma once
// Private to calib/src: what the calib readers add to the core YAML reader
// (tangent/core/yaml_reader.hpp, which does the parsing, the format/version header and the
// file:line:column:key diagnostics).

#include <optional>

#include "tangent/core/yaml_reader.hpp"

namespace tangent::calib::detail {

using tangent::detail::YamlNode;
using tangent::detail::YamlReader;

// A count or a size: an integer in [1, 1000000] (board squares, image sizes, matrix rows and
// columns, views). nullopt after reporting the problem (nothing when the key is missing:
// YamlReader::required reports that).
std::optional<int> positiveInt(YamlReader& r, const YamlNode& n);

}  // namespace tangent::calib::detail
