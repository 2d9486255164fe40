#include "tangent/constraints/filter_config.hpp"

#include <filesystem>
#include <set>

#include "tangent/constraints/detail/yaml_reader.hpp"
#include "tangent/constraints/srdf.hpp"

namespace tangent::constraints {

Result<FilterFile> parseFilterFile(const std::string& text, const std::string& filename) {
  using detail::YamlNode;
  Diagnostics errors;
  detail::YamlReader r(filename, &errors);
  auto root = r.parse(text);
  if (!root) return errors;
  r.header(*root, kFilterFormat, 1);
  FilterFile f;
  auto& a = f.filter.atacom;
  if (auto v = r.positive(r.required(*root, "rate_hz"))) f.rate_hz = *v;
  if (auto v = r.string(r.required(*root, "slack"))) {
    if (*v == "exp") a.slack = SlackFunction::kExp;
    else if (*v == "linear") a.slack = SlackFunction::kLinear;
    else if (*v == "soft_corner") a.slack = SlackFunction::kSoftCorner;
    else r.error(r.optional(*root, "slack"), "unknown slack function '" + *v + "' (exp, linear or soft_corner)");
  }
  const YamlNode beta = r.required(*root, "beta");
  if (beta.present() && beta.node.IsScalar()) {
    if (auto v = r.positive(beta)) f.filter.beta_joint = f.filter.beta_scene = f.filter.beta_self = f.filter.beta_point = *v;
  } else if (beta.present() && r.expectMap(beta)) {
    for (auto [key, out] : {std::pair{"joint_limit", &f.filter.beta_joint}, {"scene", &f.filter.beta_scene},
                            {"self_collision", &f.filter.beta_self}, {"link_point", &f.filter.beta_point}}) {
      if (auto n = r.optional(beta, key); n.present())
        if (auto v = r.positive(n)) *out = *v;
    }
  }
  if (auto v = r.positive(r.required(*root, "tau"))) {
    if (*v >= 1) r.error(r.optional(*root, "tau"), "must be < 1");
    a.tau = *v;
  }
  if (auto n = r.optional(*root, "slack_velocity"); n.present())
    if (auto v = r.positive(n)) a.slack_velocity = *v;
  if (auto n = r.optional(*root, "lambda_c"); n.present())
    if (auto v = r.positive(n)) {
      a.lambda_c = *v;
      f.lambda_c_given = true;
    }
  if (auto n = r.optional(*root, "drift_clipping"); n.present())
    if (auto v = r.boolean(n)) a.drift_clipping = *v;
  if (auto g = r.optional(*root, "guard"); g.present() && r.expectMap(g)) {
    if (auto n = r.optional(g, "gamma"); n.present())
      if (auto v = r.nonNegative(n)) {
        if (*v > 1) r.error(n, "must be in [0, 1]");
        f.filter.guard_gamma = *v;
      }
    if (auto n = r.optional(g, "curvature"); n.present())
      if (auto v = r.nonNegative(n)) f.filter.guard_curvature = *v;
  }
  if (auto n = r.optional(*root, "stale_after"); n.present())
    if (auto v = r.positive(n)) f.filter.stale_after_s = *v;
  if (auto n = r.optional(*root, "velocity_scale"); n.present())
    if (auto v = r.positive(n)) f.velocity_scale = *v;
  if (auto n = r.optional(*root, "deceleration"); n.present())
    if (auto v = r.positive(n)) f.deceleration_radps2 = *v;
  if (auto n = r.optional(*root, "joint_margin"); n.present())
    if (auto v = r.nonNegative(n)) f.rows.joint_margin_rad = *v;
  if (auto n = r.optional(*root, "scene_links"); n.present())
    if (auto v = r.strings(n)) f.rows.scene_links = *v;
  if (auto sc = r.optional(*root, "self_collision"); sc.present() && r.expectMap(sc)) {
    if (auto n = r.optional(sc, "margin"); n.present())
      if (auto v = r.nonNegative(n)) f.rows.self_collision_margin_m = *v;
    // an SRDF (relative to this file) derives the pairs; explicit pairs are added to those
    const YamlNode srdf = r.optional(sc, "srdf");
    if (srdf.present())
      if (auto v = r.string(srdf)) {
        const std::filesystem::path path(*v);
        f.self_collision_srdf =
            path.is_absolute() ? *v : (std::filesystem::path(filename).parent_path() / path).lexically_normal().string();
      }
    const YamlNode pairs = srdf.present() ? r.optional(sc, "pairs") : r.required(sc, "pairs");
    for (const auto& pair : pairs.present() ? r.items(pairs) : std::vector<YamlNode>{}) {
      if (auto v = r.strings(pair)) {
        if (v->size() != 2) {
          r.error(pair, "a pair is two link names");
        } else {
          f.rows.self_collision_pairs.emplace_back((*v)[0], (*v)[1]);
        }
      }
    }
  }
  if (auto lp = r.optional(*root, "link_points"); lp.present()) {
    for (const auto& item : r.items(lp)) {
      if (!r.expectMap(item)) continue;
      LinkPointRow row;
      if (auto v = r.string(r.required(item, "name"))) row.name = *v;
      if (auto v = r.string(r.required(item, "link"))) row.link = *v;
      if (auto n = r.optional(item, "point"); n.present())
        if (auto v = r.vector3(n)) row.point_link_m = *v;
      const YamlNode axis = r.required(item, "axis");
      if (auto v = r.string(axis)) {
        if (*v == "x") row.axis = 0;
        else if (*v == "y") row.axis = 1;
        else if (*v == "z") row.axis = 2;
        else r.error(axis, "must be x, y or z");
      }
      const YamlNode lo = r.optional(item, "min"), hi = r.optional(item, "max");
      if (lo.present() == hi.present()) {
        r.error(item, "give exactly one of min or max");
      } else if (auto v = r.number(lo.present() ? lo : hi)) {
        row.bound_m = *v;
        row.upper = hi.present();
      }
      f.rows.link_points.push_back(row);
    }
  }
  if (!errors.empty()) return errors;
  return f;
}

Result<FilterFile> readFilterFile(const std::string& path) { return detail::parseFile(path, parseFilterFile); }

Result<RowSetOptions> rowOptions(const FilterFile& file, const RobotModel& model, const SphereCover& cover) {
  RowSetOptions options = file.rows;
  if (file.self_collision_srdf.empty()) return options;
  auto srdf = readSrdf(file.self_collision_srdf);
  if (!srdf) return srdf.errors();
  auto derived = selfCollisionPairs(model, cover, *srdf);
  if (!derived) return derived.errors();
  // explicit pairs first, then the derived ones not already listed (in either order)
  std::set<std::pair<std::string, std::string>> seen;
  for (const auto& [a, b] : options.self_collision_pairs) seen.emplace(std::min(a, b), std::max(a, b));
  for (const auto& [a, b] : *derived)
    if (seen.emplace(std::min(a, b), std::max(a, b)).second) options.self_collision_pairs.emplace_back(a, b);
  return options;
}

FilterConfig makeConfig(const FilterFile& file, const RobotModel& model, double rate_hz) {
  FilterConfig c = file.filter;
  const double rate = rate_hz > 0 ? rate_hz : file.rate_hz;
  c.dt_s = 1 / rate;
  if (!file.lambda_c_given) c.atacom.lambda_c = rate;  // the reference default 1/dt
  c.v_max.resize(model.dof());
  c.a_max.resize(model.dof());
  for (int j = 0; j < model.dof(); ++j) {
    c.v_max[j] = file.velocity_scale * model.limits()[static_cast<std::size_t>(j)].velocity;
    const double a = model.limits()[static_cast<std::size_t>(j)].acceleration;
    c.a_max[j] = a > 0 ? std::min(a, file.deceleration_radps2) : file.deceleration_radps2;
  }
  return c;
}

}  // namespace tangent::constraints
