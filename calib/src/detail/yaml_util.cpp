#include "detail/yaml_util.hpp"

#include <string>

namespace tangent::calib::detail {

std::optional<int> positiveInt(YamlReader& r, const YamlNode& n) {
  const auto v = r.integer(n);
  if (!v) return std::nullopt;
  if (*v < 1 || *v > 1000000) {
    r.error(n, "expected a positive integer (at most 1000000), got " + std::to_string(*v));
    return std::nullopt;
  }
  return static_cast<int>(*v);
}

}  // namespace tangent::calib::detail
