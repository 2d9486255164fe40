#include "tangent/constraints/filter_config.hpp"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>

#include "tangent/core/yaml_reader.hpp"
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
        if (*v >= 1) r.error(n, "must be in [0, 1)");
        f.filter.guard_gamma = *v;
      }
    if (auto n = r.optional(g, "curvature"); n.present())
      if (auto v = r.nonNegative(n)) f.filter.guard_curvature = *v;
  }
  if (auto n = r.optional(*root, "stale_after"); n.present())
    if (auto v = r.positive(n)) f.filter.stale_after_s = *v;
  if (auto pm = r.optional(*root, "perception"); pm.present() && r.expectMap(pm)) {
    // live mode (constraints/README.md#live-boxes-and-stale-perception)
    for (const auto& item : pm.node) {
      const std::string key = item.first.as<std::string>("");
      if (key != "trust_age" && key != "brake_age" && key != "object_speed_max")
        r.error(r.optional(pm, key.c_str()), "unknown key (trust_age, brake_age or object_speed_max)");
    }
    if (auto n = r.optional(pm, "trust_age"); n.present())
      if (auto v = r.positive(n)) f.filter.perception_trust_s = *v;
    const YamlNode brake = r.optional(pm, "brake_age");
    if (brake.present())
      if (auto v = r.positive(brake)) f.filter.perception_brake_s = *v;
    if (!(f.filter.perception_brake_s > f.filter.perception_trust_s))
      r.error(brake.present() ? brake : pm, "brake_age must be > trust_age");
    if (auto n = r.optional(pm, "object_speed_max"); n.present())
      if (auto v = r.nonNegative(n)) f.filter.object_speed_max_mps = *v;
  }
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
  if (auto pm = r.optional(*root, "plane_margins"); pm.present()) {
    for (const auto& item : r.items(pm)) {
      if (!r.expectMap(item)) continue;
      std::string link;
      double margin = 0;
      if (auto v = r.string(r.required(item, "link"))) link = *v;
      if (auto v = r.nonNegative(r.required(item, "margin"))) margin = *v;
      f.rows.plane_margins.emplace_back(link, margin);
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
  // 0 means the file's rate; anything else is taken as given, so a negative or NaN rate reaches
  // AtacomFilter::create() as a bad dt_s instead of silently becoming the file's rate
  const double rate = rate_hz == 0 ? file.rate_hz : rate_hz;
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

namespace {
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

Diagnostics validate(const FilterConfig& c, int dof) {
  Diagnostics errors;
  auto fail = [&](const char* key, const std::string& message) { errors.push_back({"", 0, 0, key, message}); };
  auto positive = [&](const char* key, double v) {
    if (!(std::isfinite(v) && v > 0)) fail(key, "must be finite and > 0, got " + number(v));
  };
  positive("dt_s", c.dt_s);
  const auto slack = static_cast<int>(c.atacom.slack);
  if (slack < static_cast<int>(SlackFunction::kExp) || slack > static_cast<int>(SlackFunction::kSoftCorner))
    fail("atacom.slack", "unknown slack function " + std::to_string(slack));
  // τ < 1: the slack derivative is clipped to [τ, 1/τ] (and soft-corner's 1/τ - 1 must stay > 0)
  if (!(c.atacom.tau > 0 && c.atacom.tau < 1)) fail("atacom.tau", "must be in (0, 1), got " + number(c.atacom.tau));
  positive("atacom.slack_velocity", c.atacom.slack_velocity);
  positive("atacom.lambda_c", c.atacom.lambda_c);
  positive("beta_joint", c.beta_joint);
  positive("beta_scene", c.beta_scene);
  positive("beta_self", c.beta_self);
  positive("beta_point", c.beta_point);
  // γ = 1 would let a row close its whole distance in one step (bound max(k, 0))
  if (!(c.guard_gamma >= 0 && c.guard_gamma < 1)) fail("guard_gamma", "must be in [0, 1), got " + number(c.guard_gamma));
  if (!(std::isfinite(c.guard_curvature) && c.guard_curvature >= 0))
    fail("guard_curvature", "must be finite and >= 0, got " + number(c.guard_curvature));
  positive("stale_after_s", c.stale_after_s);
  positive("perception_trust_s", c.perception_trust_s);
  // relative to a valid trust age only, so that one broken field gives one diagnostic
  const bool trust_ok = std::isfinite(c.perception_trust_s) && c.perception_trust_s > 0;
  if (!(std::isfinite(c.perception_brake_s) && (!trust_ok || c.perception_brake_s > c.perception_trust_s)))
    fail("perception_brake_s", "must be finite and > perception_trust_s (" + number(c.perception_trust_s) + "), got " +
                                   number(c.perception_brake_s));
  if (!(std::isfinite(c.object_speed_max_mps) && c.object_speed_max_mps >= 0))
    fail("object_speed_max_mps", "must be finite and >= 0, got " + number(c.object_speed_max_mps));
  auto perJoint = [&](const char* key, const Eigen::VectorXd& v, const char* unit) {
    if (v.size() == 0) return;
    if (v.size() != dof) {
      fail(key, "has " + std::to_string(v.size()) + " entries, the robot has " + std::to_string(dof) + " joints");
      return;
    }
    for (Eigen::Index j = 0; j < v.size(); ++j)
      if (!(std::isfinite(v[j]) && v[j] > 0))
        fail(key, "entry " + std::to_string(j) + " is " + number(v[j]) + " " + unit + ", must be finite and > 0");
  };
  perJoint("v_max", c.v_max, "rad/s");
  perJoint("a_max", c.a_max, "rad/s^2");
  return errors;
}

}  // namespace tangent::constraints
