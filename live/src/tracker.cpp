#include "tangent/live/tracker.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace tangent::live {

void alignAxes(const Eigen::Matrix3d& R_reference, Eigen::Matrix3d* R_base_box, Eigen::Vector3d* size_m) {
  static constexpr int kPermutations[6][3] = {{0, 1, 2}, {1, 2, 0}, {2, 0, 1}, {0, 2, 1}, {2, 1, 0}, {1, 0, 2}};
  static constexpr int kParity[6] = {1, 1, 1, -1, -1, -1};
  const Eigen::Matrix3d R = *R_base_box;
  // dot[i][j]: reference axis i against box axis j
  Eigen::Matrix3d dot = R_reference.transpose() * R;
  double best = -4;
  int best_p = 0, best_signs = 0;
  for (int p = 0; p < 6; ++p)
    for (int signs = 0; signs < 8; ++signs) {
      int sign_product = 1;
      double trace = 0;
      for (int i = 0; i < 3; ++i) {
        const int s = (signs >> i) & 1 ? -1 : 1;
        sign_product *= s;
        trace += s * dot(i, kPermutations[p][i]);
      }
      if (sign_product * kParity[p] < 0) continue;  // a reflection, not the same box's frame
      if (trace > best + 1e-12) {
        best = trace;
        best_p = p;
        best_signs = signs;
      }
    }
  const Eigen::Vector3d size = *size_m;
  for (int i = 0; i < 3; ++i) {
    const int j = kPermutations[best_p][i];
    R_base_box->col(i) = ((best_signs >> i) & 1 ? -1.0 : 1.0) * R.col(j);
    (*size_m)[i] = size[j];
  }
}

BoxTracker::BoxTracker(const TrackerOptions& options) : options_(options) {
  options_.capacity = std::max(0, options_.capacity);
  options_.window_samples = std::max(1, options_.window_samples);
  tracks_.resize(static_cast<std::size_t>(options_.capacity));
  for (auto& track : tracks_) track.history.resize(static_cast<std::size_t>(options_.window_samples));
  seen_.assign(tracks_.size(), 0);
}

void BoxTracker::observe(Track* track, const constraints::Box& box, double t) {
  Eigen::Matrix3d R = box.R_base_box;
  Eigen::Vector3d size = box.size_m;
  // a new track starts from the axes nearest the base frame's, an old one from its last frame's
  alignAxes(track->count ? track->box.R_base_box : Eigen::Matrix3d::Identity(), &R, &size);
  Observation& o = track->history[static_cast<std::size_t>(track->head)];
  o.t = t;
  o.center_m = box.center_m;
  o.R = R;
  track->head = (track->head + 1) % options_.window_samples;
  track->count = std::min(track->count + 1, options_.window_samples);
  track->last_seen_s = t;
  track->box.active = true;
  track->box.id = track->id;
  track->box.center_m = box.center_m;
  track->box.R_base_box = R;
  track->box.size_m = size;
  estimateVelocity(track);
}

void BoxTracker::estimateVelocity(Track* track) const {
  track->box.velocity_mps.setZero();
  track->box.angular_velocity_radps.setZero();
  if (!options_.estimate_velocity) return;
  // the observations within the window of the newest: a least-squares line through the centres,
  // and through the rotation vectors of R_i R_newest^T (= ω (t_i - t_newest) for a steady spin)
  const int n = options_.window_samples;
  const Observation& newest = track->history[static_cast<std::size_t>((track->head + n - 1) % n)];
  double st = 0;
  int used = 0;
  for (int k = 0; k < track->count; ++k) {
    const Observation& o = track->history[static_cast<std::size_t>((track->head + n - 1 - k) % n)];
    if (newest.t - o.t > options_.velocity_window_s) break;
    st += o.t - newest.t;
    ++used;
  }
  if (used < 2) return;
  const double t_mean = st / used;
  Eigen::Vector3d c_mean = Eigen::Vector3d::Zero(), r_mean = Eigen::Vector3d::Zero();
  auto rotvec = [&](const Observation& o) {
    const Eigen::AngleAxisd aa(o.R * newest.R.transpose());
    return Eigen::Vector3d(aa.angle() * aa.axis());
  };
  for (int k = 0; k < used; ++k) {
    const Observation& o = track->history[static_cast<std::size_t>((track->head + n - 1 - k) % n)];
    c_mean += o.center_m;
    r_mean += rotvec(o);
  }
  c_mean /= used;
  r_mean /= used;
  double stt = 0;
  Eigen::Vector3d sc = Eigen::Vector3d::Zero(), sr = Eigen::Vector3d::Zero();
  for (int k = 0; k < used; ++k) {
    const Observation& o = track->history[static_cast<std::size_t>((track->head + n - 1 - k) % n)];
    const double dt = o.t - newest.t - t_mean;
    stt += dt * dt;
    sc += dt * (o.center_m - c_mean);
    sr += dt * (rotvec(o) - r_mean);
  }
  if (!(stt > 0)) return;
  track->box.velocity_mps = sc / stt;
  track->box.angular_velocity_radps = sr / stt;
}

constraints::LiveBox BoxTracker::grown(const Track& track, double time_s) const {
  // held where it was last seen, grown by the furthest it can have gone since (every side)
  constraints::LiveBox out = track.box;
  out.size_m.array() += 2 * options_.object_speed_max_mps * std::max(0.0, time_s - track.last_seen_s);
  return out;
}

void BoxTracker::reachable(double time_s, std::vector<constraints::LiveBox>* boxes) const {
  boxes->clear();
  for (const Track& track : tracks_)
    if (track.active) boxes->push_back(grown(track, time_s));
}

TrackerUpdate BoxTracker::update(const std::vector<constraints::Box>& boxes, double capture_time_s, long long sequence,
                                 constraints::ConstraintSnapshot* snapshot) {
  TrackerUpdate u;
  if (!std::isfinite(capture_time_s) || (any_ && !(capture_time_s > last_time_s_))) {
    u.accepted = false;
    return u;
  }
  any_ = true;
  last_time_s_ = capture_time_s;
  std::fill(seen_.begin(), seen_.end(), 0);
  for (const auto& box : boxes) {
    Track* track = nullptr;
    for (std::size_t s = 0; s < tracks_.size(); ++s)
      if (tracks_[s].active && tracks_[s].id == box.id) {
        track = &tracks_[s];
        seen_[s] = 1;
        break;
      }
    if (!track) {
      for (std::size_t s = 0; s < tracks_.size(); ++s)
        if (!tracks_[s].active && !seen_[s]) {
          track = &tracks_[s];
          track->active = true;
          track->id = box.id;
          track->count = track->head = 0;
          seen_[s] = 1;
          ++u.started;
          break;
        }
    }
    if (!track) {
      ++u.overflow;
      continue;
    }
    observe(track, box, capture_time_s);
    ++u.seen;
  }
  snapshot->boxes.resize(tracks_.size());
  snapshot->capture_time_s = capture_time_s;
  snapshot->sequence = sequence;
  snapshot->untracked = u.overflow;  // the filter brakes while obstacles are missing from it
  for (std::size_t s = 0; s < tracks_.size(); ++s) {
    Track& track = tracks_[s];
    constraints::LiveBox& out = snapshot->boxes[s];
    if (track.active && !seen_[s]) {
      const double unseen = capture_time_s - track.last_seen_s;
      if (unseen > options_.forget_after_s) {
        track.active = false;
        ++u.forgotten;
      } else {
        out = grown(track, capture_time_s);
        ++u.held;
        continue;
      }
    }
    if (track.active) {
      out = track.box;
    } else {
      out = constraints::LiveBox{};
    }
  }
  return u;
}

}  // namespace tangent::live
