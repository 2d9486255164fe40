#include "tangent/constraints/constraint_set.hpp"

#include <set>

#include "tangent/core/yaml_reader.hpp"
#include "tangent/core/yaml_writer.hpp"

namespace tangent::constraints {
namespace {

using detail::YamlNode;
using detail::YamlReader;

std::optional<Workspace> readWorkspace(YamlReader& r, const YamlNode& n) {
  if (!r.expectMap(n)) return std::nullopt;
  auto lo = r.vector3(r.required(n, "min"));
  auto hi = r.vector3(r.required(n, "max"));
  if (!lo || !hi) return std::nullopt;
  bool ok = true;
  for (int i = 0; i < 3; ++i) {
    if (!((*lo)[i] < (*hi)[i])) {
      r.error(r.optional(n, "max"), std::string("min must be < max on axis ") + "xyz"[i] + " (min " +
                                        detail::yamlNumber((*lo)[i]) + ", max " +
                                        detail::yamlNumber((*hi)[i]) + ")");
      ok = false;
    }
  }
  if (!ok) return std::nullopt;
  return Workspace{*lo, *hi};
}

std::optional<Plane> readPlane(YamlReader& r, const YamlNode& n) {
  if (!r.expectMap(n)) return std::nullopt;
  Plane p;
  auto name = r.string(r.required(n, "name"));
  const YamlNode normal_node = r.required(n, "normal");
  auto normal = r.vector3(normal_node);
  auto offset = r.number(r.required(n, "offset"));
  if (normal && std::abs(normal->norm() - 1.0) > 1e-6) {
    r.error(normal_node, "normal must have unit length, its norm is " +
                             detail::yamlNumber(normal->norm()));
    normal.reset();
  }
  if (!name || !normal || !offset) return std::nullopt;
  p.name = *name;
  p.normal = *normal;
  p.offset_m = *offset;
  return p;
}

constexpr BoxSourceMethod kBoxSourceMethods[] = {
    BoxSourceMethod::kPoints, BoxSourceMethod::kPointsAndSilhouette, BoxSourceMethod::kHull};

// a share of mask pixels: a finite number in [0, 1]
std::optional<double> readShare(YamlReader& r, const YamlNode& n) {
  auto v = r.number(n);
  if (v && !(*v >= 0 && *v <= 1)) {
    r.error(n, "must be in [0, 1], got " + n.node.Scalar());
    return std::nullopt;
  }
  return v;
}

// boxes[i].source: how perception made the box. Unknown keys are ignored, as everywhere.
std::optional<BoxSource> readBoxSource(YamlReader& r, const YamlNode& n) {
  if (!r.expectMap(n)) return std::nullopt;
  const std::size_t before = r.errorCount();
  BoxSource s;
  const YamlNode method_node = r.required(n, "method");
  std::optional<BoxSourceMethod> method;
  if (auto v = r.string(method_node)) {
    method = parseBoxSourceMethod(*v);
    if (!method) {
      std::string names;
      for (BoxSourceMethod m : kBoxSourceMethods)
        names += (names.empty() ? "" : ", ") + std::string(toString(m));
      r.error(method_node, "unknown method '" + *v + "' (expected one of: " + names + ")");
    }
  }
  if (method) s.method = *method;
  const YamlNode views_node = r.required(n, "views");
  if (auto v = r.strings(views_node)) {
    if (v->empty()) r.error(views_node, "expected at least 1 camera name, got an empty list");
    std::set<std::string> seen;
    const auto items = r.items(views_node);
    for (std::size_t i = 0; i < v->size(); ++i) {
      if (!seen.insert((*v)[i]).second) r.error(items[i], "duplicate view '" + (*v)[i] + "'");
    }
    s.views = *v;
  }
  const YamlNode valid_node = r.required(n, "valid_depth_share");
  const YamlNode consistent_node = r.required(n, "consistent_depth_share");
  const auto valid = readShare(r, valid_node);
  const auto consistent = readShare(r, consistent_node);
  if (valid) s.valid_depth_share = *valid;
  if (consistent) s.consistent_depth_share = *consistent;
  if (valid && consistent && *consistent > *valid) {
    r.error(consistent_node, "must be <= valid_depth_share (" + detail::yamlNumber(*valid) +
                                 "), got " + consistent_node.node.Scalar());
  }
  if (auto node = r.optional(n, "conservative"); node.present()) {
    if (auto v = r.boolean(node)) {
      s.conservative = *v;
      // the cone of one view's mask down to the table is a hull, never a fit to points
      if (*v && method && *method != BoxSourceMethod::kHull)
        r.error(node, std::string("true only with method hull (a one-view hull), got method ") +
                          toString(*method));
    }
  }
  if (r.errorCount() != before) return std::nullopt;
  return s;
}

std::optional<Box> readBox(YamlReader& r, const YamlNode& n) {
  if (!r.expectMap(n)) return std::nullopt;
  const std::size_t before = r.errorCount();
  Box b;
  if (auto v = r.string(r.required(n, "name"))) b.name = *v;
  if (auto node = r.optional(n, "id"); node.present()) {
    if (auto v = r.integer(node)) b.id = *v;
  }
  if (auto v = r.vector3(r.required(n, "center"))) b.center_m = *v;
  if (auto v = r.rotation(r.required(n, "rotation"))) b.R_base_box = *v;
  const YamlNode size_node = r.required(n, "size");
  if (auto v = r.vector3(size_node)) {
    if ((v->array() > 0).all()) {
      b.size_m = *v;
    } else {
      r.error(size_node, "every edge length must be > 0, got " + detail::yamlVector(*v));
    }
  }
  if (auto node = r.optional(n, "velocity"); node.present()) {
    if (auto v = r.vector3(node)) b.velocity_mps = *v;
  }
  if (auto node = r.optional(n, "angular_velocity"); node.present()) {
    if (auto v = r.vector3(node)) b.angular_velocity_radps = *v;
  }
  for (const char* key : {"points", "views"}) {
    const YamlNode node = r.optional(n, key);
    if (!node.present()) continue;
    if (auto v = r.integer(node)) {
      if (*v < 0) {
        r.error(node, "must be >= 0, got " + std::to_string(*v));
      } else {
        (std::string(key) == "points" ? b.points : b.views) = *v;
      }
    }
  }
  if (auto node = r.optional(n, "source"); node.present()) b.source = readBoxSource(r, node);
  if (r.errorCount() != before) return std::nullopt;
  return b;
}

}  // namespace

const char* toString(BoxSourceMethod method) {
  switch (method) {
    case BoxSourceMethod::kPoints: return "points";
    case BoxSourceMethod::kPointsAndSilhouette: return "points+silhouette";
    case BoxSourceMethod::kHull: return "hull";
  }
  return "points";
}

std::optional<BoxSourceMethod> parseBoxSourceMethod(const std::string& text) {
  for (BoxSourceMethod m : kBoxSourceMethods)
    if (text == toString(m)) return m;
  return std::nullopt;
}

Result<ConstraintSet> parseConstraintSet(const std::string& text, const std::string& filename) {
  Diagnostics errors;
  YamlReader r(filename, &errors);
  auto root = r.parse(text);
  if (!root) return errors;
  r.header(*root, kConstraintSetFormat, kConstraintSetVersion);

  ConstraintSet set;
  if (auto v = r.string(r.required(*root, "frame"))) set.frame = *v;
  if (auto node = r.optional(*root, "created"); node.present()) {
    if (auto v = r.string(node)) set.created = *v;
  }
  if (auto node = r.optional(*root, "source"); node.present() && r.expectMap(node)) {
    if (auto s = r.optional(node, "scene"); s.present()) {
      if (auto v = r.string(s)) set.source_scene = *v;
    }
    if (auto s = r.optional(node, "tool"); s.present()) {
      if (auto v = r.string(s)) set.source_tool = *v;
    }
  }
  if (auto node = r.optional(*root, "margin"); node.present()) {
    if (auto v = r.nonNegative(node)) set.margin_m = *v;
  }
  if (auto node = r.optional(*root, "workspace"); node.present()) {
    set.workspace = readWorkspace(r, node);
  }
  // names are unique across planes and boxes, so a status can name the row's object
  std::set<std::string> names;
  auto unique = [&](const YamlNode& item) {
    const YamlNode name = r.optional(item, "name");
    if (name.present() && name.node.IsScalar() && !names.insert(name.node.Scalar()).second)
      r.error(name, "duplicate name '" + name.node.Scalar() + "'");
  };
  if (auto node = r.optional(*root, "planes"); node.present()) {
    for (const auto& item : r.items(node)) {
      unique(item);
      if (auto p = readPlane(r, item)) set.planes.push_back(*p);
    }
  }
  if (auto node = r.optional(*root, "boxes"); node.present()) {
    for (const auto& item : r.items(node)) {
      unique(item);
      if (auto b = readBox(r, item)) set.boxes.push_back(*b);
    }
  }
  if (!errors.empty()) return errors;
  return set;
}

Result<ConstraintSet> readConstraintSet(const std::string& path) {
  return detail::parseFile(path, parseConstraintSet);
}

std::string writeConstraintSet(const ConstraintSet& set) {
  using namespace detail;
  YamlOut out;
  out.field("format", kConstraintSetFormat).field("version", std::to_string(kConstraintSetVersion));
  out.field("frame", yamlString(set.frame));
  if (!set.created.empty()) out.field("created", yamlString(set.created));
  if (!set.source_scene.empty() || !set.source_tool.empty()) {
    out.open("source");
    if (!set.source_scene.empty()) out.field("scene", yamlString(set.source_scene));
    if (!set.source_tool.empty()) out.field("tool", yamlString(set.source_tool));
    out.close();
  }
  out.field("margin", yamlNumber(set.margin_m));
  if (set.workspace) {
    out.open("workspace")
        .field("min", yamlVector(set.workspace->min_m))
        .field("max", yamlVector(set.workspace->max_m))
        .close();
  }
  if (set.planes.empty()) {
    out.field("planes", "[]");
  } else {
    out.open("planes");
    for (const auto& p : set.planes) {
      out.item()
          .field("name", yamlString(p.name))
          .field("normal", yamlVector(p.normal))
          .field("offset", yamlNumber(p.offset_m))
          .close();
    }
    out.close();
  }
  if (set.boxes.empty()) {
    out.field("boxes", "[]");
  } else {
    out.open("boxes");
    for (const auto& b : set.boxes) {
      out.item().field("name", yamlString(b.name));
      if (b.id >= 0) out.field("id", std::to_string(b.id));
      out.field("center", yamlVector(b.center_m))
          .field("rotation", yamlMatrix(b.R_base_box))
          .field("size", yamlVector(b.size_m))
          .field("velocity", yamlVector(b.velocity_mps))
          .field("angular_velocity", yamlVector(b.angular_velocity_radps))
          .field("points", std::to_string(b.points))
          .field("views", std::to_string(b.views));
      if (b.source) {
        // the method names are plain YAML scalars ('+' inside a plain scalar needs no quotes)
        out.open("source")
            .field("method", toString(b.source->method))
            .field("views", yamlList(b.source->views))
            .field("valid_depth_share", yamlNumber(b.source->valid_depth_share))
            .field("consistent_depth_share", yamlNumber(b.source->consistent_depth_share))
            .field("conservative", b.source->conservative ? "true" : "false")
            .close();
      }
      out.close();
    }
    out.close();
  }
  return out.str();
}

Diagnostics saveConstraintSet(const ConstraintSet& set, const std::string& path) {
  return detail::writeTextFileAtomic(path, writeConstraintSet(set));
}

}  // namespace tangent::constraints
