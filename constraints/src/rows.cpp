#include "tangent/constraints/rows.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <set>

namespace tangent::constraints {

const char* toString(RowType type) {
  switch (type) {
    case RowType::kJointLimit: return "joint_limit";
    case RowType::kWorkspace: return "workspace";
    case RowType::kPlane: return "plane";
    case RowType::kBox: return "box";
    case RowType::kSelfCollision: return "self_collision";
    case RowType::kLinkPoint: return "link_point";
  }
  return "?";
}

double boxSignedDistance(const Eigen::Vector3d& x, const Eigen::Vector3d& center, const Eigen::Matrix3d& R,
                         const Eigen::Vector3d& size, Eigen::Vector3d* gradient) {
  const Eigen::Vector3d p = R.transpose() * (x - center);
  const Eigen::Vector3d d = p.cwiseAbs() - size / 2;
  const Eigen::Vector3d sign(p.x() < 0 ? -1 : 1, p.y() < 0 ? -1 : 1, p.z() < 0 ? -1 : 1);
  if ((d.array() > 0).any()) {
    // outside: distance to the nearest surface point
    const Eigen::Vector3d out = d.cwiseMax(0.0);
    const double dist = out.norm();
    if (gradient) *gradient = R * (out.cwiseProduct(sign) / dist);
    return dist;
  }
  // inside: the nearest face (the gradient is that face's outward normal)
  Eigen::Index axis = 0;
  const double dist = d.maxCoeff(&axis);
  if (gradient) *gradient = R.col(axis) * sign[axis];
  return dist;
}

Result<RowSet> RowSet::build(const RobotModel& model, const SphereCover& cover, const ConstraintSet& scene,
                             const RowSetOptions& options) {
  RowSet rs(model);
  const int n = model.dof();
  // joint limits (the paper's quadratic form): ((q - mid) / half)^2 - 1 <= 0
  for (int j = 0; j < n; ++j) {
    const auto& lim = model.limits()[static_cast<std::size_t>(j)];
    if (!std::isfinite(lim.lower) || !std::isfinite(lim.upper)) continue;  // continuous
    const double half = (lim.upper - lim.lower) / 2 - options.joint_margin_rad;
    if (!(half > 0)) return Diagnostics{{"", 0, 0, "joint_margin", "leaves no range for joint " + lim.name}};
    rs.joint_rows_.push_back({j, (lim.upper + lim.lower) / 2, half});
    RowInfo info;
    info.type = RowType::kJointLimit;
    info.joint = j;
    info.object = lim.name;
    rs.info_.push_back(info);
  }
  // scene spheres
  std::set<std::string> scene_links(options.scene_links.begin(), options.scene_links.end());
  for (const auto& name : options.scene_links)
    if (model.linkIndex(name) < 0) return Diagnostics{{"", 0, 0, "scene_links", "unknown link '" + name + "'"}};
  auto moved = [&](int link) {
    for (int l = link; l >= 0; l = model.links()[static_cast<std::size_t>(l)].parent)
      if (model.links()[static_cast<std::size_t>(l)].q_index >= 0) return true;
    return false;
  };
  auto sphereIndex = [&](int link, int s) {
    const auto* ls = cover.find(model.links()[static_cast<std::size_t>(link)].name);
    for (std::size_t i = 0; i < rs.spheres_.size(); ++i)
      if (rs.spheres_[i].link == link && rs.spheres_[i].center_link_m == ls->spheres[static_cast<std::size_t>(s)].center_link_m &&
          rs.spheres_[i].radius_m == ls->spheres[static_cast<std::size_t>(s)].radius_m)
        return static_cast<int>(i);
    rs.spheres_.push_back({link, ls->spheres[static_cast<std::size_t>(s)].center_link_m, ls->spheres[static_cast<std::size_t>(s)].radius_m});
    return static_cast<int>(rs.spheres_.size()) - 1;
  };
  std::vector<std::pair<int, int>> scene_sphere_ids;  // (link, sphere) for the row info
  for (const auto& ls : cover.links) {
    const int link = model.linkIndex(ls.link);
    if (link < 0) return Diagnostics{{"", 0, 0, "spheres", "link '" + ls.link + "' is not in the robot"}};
    const bool use = scene_links.empty() ? moved(link) : scene_links.count(ls.link) > 0;
    if (!use) continue;
    for (std::size_t s = 0; s < ls.spheres.size(); ++s) {
      rs.scene_spheres_.push_back(sphereIndex(link, static_cast<int>(s)));
      scene_sphere_ids.emplace_back(link, static_cast<int>(s));
    }
  }
  rs.scene_ = scene;
  rs.plane_margin_.assign(rs.scene_spheres_.size(), scene.margin_m);
  for (const auto& [name, margin] : options.plane_margins) {
    if (!(std::isfinite(margin) && margin >= 0))
      return Diagnostics{{"", 0, 0, "plane_margins", "margin of '" + name + "' must be finite and >= 0"}};
    if (model.linkIndex(name) < 0) return Diagnostics{{"", 0, 0, "plane_margins", "unknown link '" + name + "'"}};
    bool found = false;
    for (std::size_t s = 0; s < scene_sphere_ids.size(); ++s)
      if (model.links()[static_cast<std::size_t>(scene_sphere_ids[s].first)].name == name) {
        rs.plane_margin_[s] = margin;
        found = true;
      }
    if (!found)
      return Diagnostics{{"", 0, 0, "plane_margins", "link '" + name + "' has no scene spheres (add it to scene_links)"}};
  }
  auto sceneRow = [&](RowType type, std::size_t s, const std::string& object) {
    RowInfo info;
    info.type = type;
    info.link = scene_sphere_ids[s].first;
    info.sphere = scene_sphere_ids[s].second;
    info.object = object;
    rs.info_.push_back(info);
  };
  // the row order evaluate() follows: workspace, planes, boxes (sphere-major within each)
  if (scene.workspace) {
    static const char* names[6] = {"workspace -x", "workspace -y", "workspace -z", "workspace +x", "workspace +y", "workspace +z"};
    for (std::size_t s = 0; s < rs.scene_spheres_.size(); ++s)
      for (int r = 0; r < 6; ++r) sceneRow(RowType::kWorkspace, s, names[r]);
  }
  for (const auto& plane : scene.planes)
    for (std::size_t s = 0; s < rs.scene_spheres_.size(); ++s) sceneRow(RowType::kPlane, s, plane.name);
  for (const auto& box : scene.boxes)
    for (std::size_t s = 0; s < rs.scene_spheres_.size(); ++s) sceneRow(RowType::kBox, s, box.name);
  if (options.live_boxes < 0) return Diagnostics{{"", 0, 0, "live_boxes", "must be >= 0"}};
  rs.live_.assign(static_cast<std::size_t>(options.live_boxes), LiveBox{});
  for (int slot = 0; slot < options.live_boxes; ++slot)
    for (std::size_t s = 0; s < rs.scene_spheres_.size(); ++s) {
      sceneRow(RowType::kBox, s, "live slot " + std::to_string(slot));
      rs.info_.back().slot = slot;
    }
  // self-collision: every sphere pair of each listed link pair
  for (const auto& [a, b] : options.self_collision_pairs) {
    const int la = model.linkIndex(a), lb = model.linkIndex(b);
    const auto *sa = cover.find(a), *sb = cover.find(b);
    if (la < 0 || lb < 0 || !sa || !sb)
      return Diagnostics{{"", 0, 0, "self_collision", "pair " + a + " / " + b + " needs two links with spheres"}};
    for (std::size_t i = 0; i < sa->spheres.size(); ++i)
      for (std::size_t j = 0; j < sb->spheres.size(); ++j) {
        rs.self_pairs_.emplace_back(sphereIndex(la, static_cast<int>(i)), sphereIndex(lb, static_cast<int>(j)));
        RowInfo info;
        info.type = RowType::kSelfCollision;
        info.link = la;
        info.sphere = static_cast<int>(i);
        info.other_link = lb;
        info.other_sphere = static_cast<int>(j);
        info.object = a + " / " + b;
        rs.info_.push_back(info);
      }
  }
  rs.self_margin_m_ = options.self_collision_margin_m;
  for (const auto& p : options.link_points) {
    const int link = model.linkIndex(p.link);
    if (link < 0) return Diagnostics{{"", 0, 0, "link_points", "unknown link '" + p.link + "' in row " + p.name}};
    if (p.axis < 0 || p.axis > 2 || !p.point_link_m.allFinite() || !std::isfinite(p.bound_m))
      return Diagnostics{{"", 0, 0, "link_points", "row " + p.name + " has a bad axis or value"}};
    rs.points_.push_back(p);
    rs.point_links_.push_back(link);
    RowInfo info;
    info.type = RowType::kLinkPoint;
    info.link = link;
    info.object = p.name;
    rs.info_.push_back(info);
  }
  for (const auto& link : model.links()) rs.link_names_.push_back(link.name);
  rs.velocity_limits_.resize(n);
  for (int j = 0; j < n; ++j) rs.velocity_limits_[j] = model.limits()[static_cast<std::size_t>(j)].velocity;
  rs.x_.assign(rs.spheres_.size(), Eigen::Vector3d::Zero());
  rs.J_x_.assign(rs.spheres_.size(), Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n));
  rs.J_point_ = Eigen::Matrix<double, 3, Eigen::Dynamic>::Zero(3, n);
  return rs;
}

SnapshotProblem RowSet::setLiveBoxes(const std::vector<LiveBox>& boxes, int* bad_slot) {
  if (boxes.size() != live_.size()) return SnapshotProblem::kCapacity;
  for (std::size_t i = 0; i < boxes.size(); ++i)
    if (const SnapshotProblem p = check(boxes[i]); p != SnapshotProblem::kOk) {
      if (bad_slot) *bad_slot = static_cast<int>(i);
      return p;
    }
  // element-wise: the vectors have the same size, so nothing is reallocated
  for (std::size_t i = 0; i < boxes.size(); ++i) live_[i] = boxes[i];
  return SnapshotProblem::kOk;
}

std::string RowSet::describe(int row) const {
  if (row < 0 || row >= rows()) return "row " + std::to_string(row) + " (none)";
  const RowInfo& r = info_[static_cast<std::size_t>(row)];
  auto sphere = [&](int link, int s) { return linkName(link) + " sphere " + std::to_string(s); };
  switch (r.type) {
    case RowType::kJointLimit: return std::string("joint_limit ") + r.object;
    case RowType::kSelfCollision:
      return "self_collision " + sphere(r.link, r.sphere) + " / " + sphere(r.other_link, r.other_sphere);
    case RowType::kLinkPoint: return "link_point " + r.object + " (" + linkName(r.link) + ")";
    case RowType::kWorkspace: return r.object + ": " + sphere(r.link, r.sphere);  // "workspace -x: ..."
    case RowType::kBox:
      if (r.slot >= 0) {  // "box id 7 (live slot 2): ...", or "box (live slot 2, empty): ..."
        const LiveBox& b = live_[static_cast<std::size_t>(r.slot)];
        const std::string slot = "live slot " + std::to_string(r.slot);
        return (b.active ? "box id " + std::to_string(b.id) + " (" + slot + ")" : "box (" + slot + ", empty)") + ": " +
               sphere(r.link, r.sphere);
      }
      return "box " + r.object + ": " + sphere(r.link, r.sphere);
    default: return std::string(toString(r.type)) + " " + r.object + ": " + sphere(r.link, r.sphere);
  }
}

void RowSet::evaluate(const Eigen::Ref<const Eigen::VectorXd>& q, Eigen::Ref<Eigen::VectorXd> k,
                      Eigen::Ref<Eigen::MatrixXd> J, Eigen::Ref<Eigen::VectorXd> psi) {
  kin_.update(q);
  for (std::size_t s = 0; s < spheres_.size(); ++s) {
    x_[s] = kin_.pointInBase(spheres_[s].link, spheres_[s].center_link_m);
    kin_.pointJacobian(spheres_[s].link, spheres_[s].center_link_m, J_x_[s]);
  }
  J.setZero();
  psi.setZero();
  int row = 0;
  for (const auto& jr : joint_rows_) {
    const double e = q[jr.q] - jr.mid;
    k[row] = e * e / (jr.half * jr.half) - 1;
    J(row, jr.q) = 2 * e / (jr.half * jr.half);
    ++row;
  }
  const double margin = scene_.margin_m;
  if (scene_.workspace) {
    for (int s : scene_spheres_) {
      const auto& sp = spheres_[static_cast<std::size_t>(s)];
      const auto& x = x_[static_cast<std::size_t>(s)];
      const auto& Js = J_x_[static_cast<std::size_t>(s)];
      for (int a = 0; a < 3; ++a) {  // x_min - x + r + δ <= 0
        k[row] = scene_.workspace->min_m[a] - x[a] + sp.radius_m + margin;
        J.row(row) = -Js.row(a);
        ++row;
      }
      for (int a = 0; a < 3; ++a) {  // x - x_max + r + δ <= 0
        k[row] = x[a] - scene_.workspace->max_m[a] + sp.radius_m + margin;
        J.row(row) = Js.row(a);
        ++row;
      }
    }
  }
  for (const auto& plane : scene_.planes) {
    for (std::size_t i = 0; i < scene_spheres_.size(); ++i) {  // offset - n.x + r + δ <= 0 (δ per link)
      const int s = scene_spheres_[i];
      const auto& sp = spheres_[static_cast<std::size_t>(s)];
      k[row] = plane.offset_m - plane.normal.dot(x_[static_cast<std::size_t>(s)]) + sp.radius_m + plane_margin_[i];
      J.row(row).noalias() = -plane.normal.transpose() * J_x_[static_cast<std::size_t>(s)];
      ++row;
    }
  }
  for (const auto& box : scene_.boxes) {
    for (int s : scene_spheres_) {  // r + δ - sd(x) <= 0
      const auto& sp = spheres_[static_cast<std::size_t>(s)];
      const auto& x = x_[static_cast<std::size_t>(s)];
      Eigen::Vector3d grad;
      const double sd = boxSignedDistance(x, box.center_m, box.R_base_box, box.size_m, &grad);
      k[row] = sp.radius_m + margin - sd;
      J.row(row).noalias() = -grad.transpose() * J_x_[static_cast<std::size_t>(s)];
      // moving box: dk/dt = ∇sd . (v + ω × (x - c)) (constraints/README.md#oriented-boxes)
      psi[row] = grad.dot(box.velocity_mps + box.angular_velocity_radps.cross(x - box.center_m));
      ++row;
    }
  }
  // live boxes (constraints/README.md#live-boxes-and-stale-perception): each placed where its velocity
  // takes it in timing_.extrapolate_s, its clearance grown by timing_.inflation_m
  for (const auto& box : live_) {
    if (!box.active) {
      for (std::size_t s = 0; s < scene_spheres_.size(); ++s) k[row++] = kOffRow;  // J, ψ stay 0
      continue;
    }
    const double t = timing_.extrapolate_s;
    const Eigen::Vector3d center = box.center_m + t * box.velocity_mps;
    Eigen::Matrix3d R = box.R_base_box;
    const double w = box.angular_velocity_radps.norm();
    if (t != 0 && w > 0) R = Eigen::AngleAxisd(w * t, box.angular_velocity_radps / w).toRotationMatrix() * R;
    for (int s : scene_spheres_) {
      const auto& sp = spheres_[static_cast<std::size_t>(s)];
      const auto& x = x_[static_cast<std::size_t>(s)];
      Eigen::Vector3d grad;
      const double sd = boxSignedDistance(x, center, R, box.size_m, &grad);
      k[row] = sp.radius_m + margin + timing_.inflation_m - sd;
      J.row(row).noalias() = -grad.transpose() * J_x_[static_cast<std::size_t>(s)];
      psi[row] = timing_.inflation_rate_mps;
      if (timing_.drift) psi[row] += grad.dot(box.velocity_mps + box.angular_velocity_radps.cross(x - center));
      ++row;
    }
  }
  for (const auto& [a, b] : self_pairs_) {  // r_a + r_b + δ - |x_a - x_b| <= 0
    const Eigen::Vector3d d = x_[static_cast<std::size_t>(a)] - x_[static_cast<std::size_t>(b)];
    const double dist = d.norm();
    k[row] = spheres_[static_cast<std::size_t>(a)].radius_m + spheres_[static_cast<std::size_t>(b)].radius_m + self_margin_m_ - dist;
    if (dist > 1e-12)
      J.row(row).noalias() = -(d / dist).transpose() * (J_x_[static_cast<std::size_t>(a)] - J_x_[static_cast<std::size_t>(b)]);
    ++row;
  }
  for (std::size_t p = 0; p < points_.size(); ++p) {
    const auto& pr = points_[p];
    const Eigen::Vector3d x = kin_.pointInBase(point_links_[p], pr.point_link_m);
    kin_.pointJacobian(point_links_[p], pr.point_link_m, J_point_);
    const double sign = pr.upper ? 1 : -1;  // upper: x - b <= 0; lower: b - x <= 0
    k[row] = sign * (x[pr.axis] - pr.bound_m);
    J.row(row) = sign * J_point_.row(pr.axis);
    ++row;
  }
}

}  // namespace tangent::constraints
