#pragma once
// Internal: the pieces of the render spec reader that the ground-truth reader shares (objects,
// table, colours, unknown-key checks).

#include <vector>
#include <optional>
#include <string>

#include "tangent/core/yaml_reader.hpp"
#include "tangent/render/render.hpp"

namespace tangent::render::detail {

using tangent::detail::YamlNode;
using tangent::detail::YamlReader;

// reports every key of map `n` not in `allowed` (a typo would otherwise be silently ignored)
void checkKeys(YamlReader& r, const YamlNode& n, const std::vector<const char*>& allowed);
std::optional<std::array<std::uint8_t, 3>> readColour(YamlReader& r, const YamlNode& n);
bool readTable(YamlReader& r, const YamlNode& n, Table* table);
// `material: NAME` or `material: {type: NAME, ...}` (geometry.hpp: MaterialModel)
bool readMaterial(YamlReader& r, const YamlNode& n, MaterialModel* material);
// An object: shape and dimensions, and either T_base_object (4x4) or, with `table` given, a pose
// on the table {x, y, yaw | yaw_deg} that stands it on the table's top face. Mesh paths are
// relative to `base_dir`. `extra_keys` are allowed beside (the ground truth's box, pixel counts).
// placed_by_keyframes: the pose comes from the object's motion keyframes, so the object must not
// give one (T_base_object is left at identity for the caller to set).
std::optional<RenderObject> readObject(YamlReader& r, const YamlNode& n, const Table* table,
                                       const std::string& base_dir, std::size_t index,
                                       const std::vector<const char*>& extra_keys = {},
                                       bool placed_by_keyframes = false);
// distinct default colours, by position in the object list
std::array<std::uint8_t, 3> defaultColour(std::size_t index);

}  // namespace tangent::render::detail
