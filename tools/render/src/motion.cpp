// Object motion of a moving scene: constant velocity or keyframes (render.hpp: ObjectMotion).
#include <algorithm>

#include "tangent/render/render.hpp"

namespace tangent::render {

ObjectState ObjectMotion::stateAt(const Eigen::Isometry3d& T_base_object_start, double t_s) const {
  ObjectState s;
  if (keyframes.empty()) {
    s.T_base_object = T_base_object_start;
    s.velocity_mps = velocity_mps;
    s.angular_velocity_radps = angular_velocity_radps;
    // t = 0 returns the start pose bit for bit (no rotation by a zero angle in between)
    if (t_s == 0) return s;
    s.T_base_object.translation() = T_base_object_start.translation() + velocity_mps * t_s;
    const double rate_radps = angular_velocity_radps.norm();
    if (rate_radps > 0)
      s.T_base_object.linear() =
          Eigen::AngleAxisd(rate_radps * t_s, angular_velocity_radps / rate_radps).toRotationMatrix() *
          T_base_object_start.linear();
    return s;
  }
  // the segment [t_i, t_i+1) holding t; before the first keyframe (t < 0) the object is at it
  const auto after = std::upper_bound(keyframes.begin(), keyframes.end(), t_s,
                                      [](double t, const Keyframe& k) { return t < k.t_s; });
  if (after == keyframes.begin()) {
    s.T_base_object = keyframes.front().T_base_object;
    return s;
  }
  const Keyframe& a = *(after - 1);
  if (after == keyframes.end()) {
    s.T_base_object = a.T_base_object;  // resting at the last keyframe
    return s;
  }
  const Keyframe& b = *after;
  const double dt_s = b.t_s - a.t_s;
  s.velocity_mps = (b.T_base_object.translation() - a.T_base_object.translation()) / dt_s;
  // slerp from R_a to R_b turns about one fixed base-frame axis: that of R_b R_a^T
  const Eigen::AngleAxisd turn(b.T_base_object.linear() * a.T_base_object.linear().transpose());
  s.angular_velocity_radps = turn.axis() * (turn.angle() / dt_s);
  if (t_s == a.t_s) {
    s.T_base_object = a.T_base_object;  // exactly the keyframe, not its quaternion round trip
    return s;
  }
  const double f = (t_s - a.t_s) / dt_s;
  const Eigen::Quaterniond q_a(a.T_base_object.linear()), q_b(b.T_base_object.linear());
  s.T_base_object = Eigen::Isometry3d::Identity();
  s.T_base_object.linear() = q_a.slerp(f, q_b).toRotationMatrix();
  s.T_base_object.translation() = a.T_base_object.translation() + f * (b.T_base_object.translation() - a.T_base_object.translation());
  return s;
}

double RenderSpec::frameTime(std::size_t frame_index) const {
  return frame_rate_hz > 0 ? static_cast<double>(frame_index) / frame_rate_hz : 0.0;
}

std::vector<ObjectState> RenderSpec::statesAt(double t_s) const {
  std::vector<ObjectState> states;
  states.reserve(objects.size());
  for (const auto& o : objects) {
    const auto m = motions.find(o.id);
    if (m == motions.end()) {
      ObjectState still;
      still.T_base_object = o.T_base_object;
      states.push_back(still);
    } else {
      states.push_back(m->second.stateAt(o.T_base_object, t_s));
    }
  }
  return states;
}

std::vector<RenderObject> RenderSpec::objectsAt(double t_s) const {
  std::vector<RenderObject> placed = objects;
  const std::vector<ObjectState> states = statesAt(t_s);
  for (std::size_t i = 0; i < placed.size(); ++i) placed[i].T_base_object = states[i].T_base_object;
  return placed;
}

}  // namespace tangent::render
