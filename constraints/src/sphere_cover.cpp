#include "tangent/constraints/sphere_cover.hpp"

#include <set>

#include "tangent/core/yaml_reader.hpp"
#include "tangent/core/yaml_writer.hpp"

namespace tangent::constraints {

std::size_t SphereCover::sphereCount() const {
  std::size_t n = 0;
  for (const auto& l : links) n += l.spheres.size();
  return n;
}

const LinkSpheres* SphereCover::find(const std::string& link) const {
  for (const auto& l : links)
    if (l.link == link) return &l;
  return nullptr;
}

Result<SphereCover> parseSphereCover(const std::string& text, const std::string& filename) {
  using detail::YamlNode;
  Diagnostics errors;
  detail::YamlReader r(filename, &errors);
  auto root = r.parse(text);
  if (!root) return errors;
  r.header(*root, kSphereCoverFormat, kSphereCoverVersion);

  SphereCover cover;
  if (auto v = r.string(r.required(*root, "robot"))) cover.robot = *v;
  if (auto src = r.optional(*root, "source"); src.present() && r.expectMap(src)) {
    if (auto n = r.optional(src, "urdf"); n.present()) {
      if (auto v = r.string(n)) cover.source_urdf = *v;
    }
    if (auto n = r.optional(src, "meshes"); n.present()) {
      if (auto v = r.string(n)) cover.source_meshes = *v;
    }
    if (auto n = r.optional(src, "tolerance"); n.present()) {
      if (auto v = r.nonNegative(n)) cover.tolerance_m = *v;
    }
    // the fit report, as the sphere tool writes it
    if (auto n = r.optional(src, "links"); n.present()) {
      for (const auto& item : r.items(n)) {
        if (!r.expectMap(item)) continue;
        LinkCoverStats st;
        if (auto v = r.string(r.required(item, "link"))) st.link = *v;
        auto count = [&](const char* key, int* out) {
          if (auto x = r.optional(item, key); x.present())
            if (auto v = r.integer(x)) *out = static_cast<int>(*v);
        };
        auto real = [&](const char* key, double* out) {
          if (auto x = r.optional(item, key); x.present())
            if (auto v = r.number(x)) *out = *v;
        };
        count("spheres", &st.spheres);
        count("triangles", &st.triangles);
        count("open_edges", &st.open_edges);
        real("coverage", &st.coverage);
        real("max_gap", &st.max_gap_m);
        real("union_volume", &st.union_volume_m3);
        real("mesh_volume", &st.mesh_volume_m3);
        cover.stats.push_back(st);
      }
    }
  }
  std::set<std::string> seen;
  const YamlNode links = r.required(*root, "links");
  for (const auto& item : r.items(links)) {
    if (!r.expectMap(item)) continue;
    LinkSpheres ls;
    const YamlNode link_node = r.required(item, "link");
    if (auto v = r.string(link_node)) {
      ls.link = *v;
      if (!seen.insert(ls.link).second) r.error(link_node, "duplicate link '" + ls.link + "'");
    }
    for (const auto& s : r.items(r.required(item, "spheres"))) {
      if (!r.expectMap(s)) continue;
      auto c = r.vector3(r.required(s, "center"));
      auto rad = r.positive(r.required(s, "radius"));
      if (c && rad) ls.spheres.push_back({*c, *rad});
    }
    cover.links.push_back(std::move(ls));
  }
  if (!errors.empty()) return errors;
  return cover;
}

Result<SphereCover> readSphereCover(const std::string& path) {
  return detail::parseFile(path, parseSphereCover);
}

std::string writeSphereCover(const SphereCover& cover) {
  using namespace detail;
  YamlOut out;
  out.field("format", kSphereCoverFormat).field("version", std::to_string(kSphereCoverVersion));
  out.field("robot", yamlString(cover.robot));
  out.open("source");
  if (!cover.source_urdf.empty()) out.field("urdf", yamlString(cover.source_urdf));
  if (!cover.source_meshes.empty()) out.field("meshes", yamlString(cover.source_meshes));
  out.field("tolerance", yamlNumber(cover.tolerance_m));
  if (!cover.stats.empty()) {
    double uv = 0, mv = 0;
    int n = 0;
    out.open("links");
    for (const auto& st : cover.stats) {
      out.element("{link: " + yamlString(st.link) + ", spheres: " + std::to_string(st.spheres) +
                  ", triangles: " + std::to_string(st.triangles) + ", open_edges: " + std::to_string(st.open_edges) +
                  ", coverage: " + yamlNumber(st.coverage) + ", max_gap: " + yamlNumber(st.max_gap_m) +
                  ", union_volume: " + yamlNumber(st.union_volume_m3) + ", mesh_volume: " + yamlNumber(st.mesh_volume_m3) +
                  ", excess_ratio: " + yamlNumber(st.excess_ratio()) + "}");
      uv += st.union_volume_m3;
      mv += st.mesh_volume_m3;
      n += st.spheres;
    }
    out.close();
    out.field("total", "{spheres: " + std::to_string(n) + ", union_volume: " + yamlNumber(uv) +
                           ", mesh_volume: " + yamlNumber(mv) + ", excess_ratio: " + yamlNumber(mv > 0 ? uv / mv : 0) + "}");
  }
  out.close();
  if (cover.links.empty()) {
    out.field("links", "[]");
  } else {
    out.open("links");
    for (const auto& l : cover.links) {
      out.item().field("link", yamlString(l.link));
      if (l.spheres.empty()) {
        out.field("spheres", "[]");
      } else {
        out.open("spheres");
        for (const auto& s : l.spheres)
          out.element("{center: " + yamlVector(s.center_link_m) +
                      ", radius: " + yamlNumber(s.radius_m) + "}");
        out.close();
      }
      out.close();
    }
    out.close();
  }
  return out.str();
}

Diagnostics saveSphereCover(const SphereCover& cover, const std::string& path) {
  return detail::writeTextFileAtomic(path, writeSphereCover(cover));
}

}  // namespace tangent::constraints
