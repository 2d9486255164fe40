#pragma once
// Box tracking for live mode (live/README.md#tracking): the boxes perception fits to one frame set
// become the slots of a ConstraintSnapshot. An object id keeps its slot while it is seen; its box
// keeps its axis order and signs from frame to frame; its linear and angular velocities are
// estimated over the recent frames and go into the snapshot, where the filter's drift term uses
// them. No OpenCV, no PCL, no allocation once every slot has filled its history.

#include <Eigen/Core>

#include <vector>

#include "tangent/constraints/constraint_set.hpp"
#include "tangent/constraints/snapshot.hpp"

namespace tangent::live {

struct TrackerOptions {
  int capacity = 16;                 // slots: the filter's RowSetOptions::live_boxes
  double velocity_window_s = 0.25;   // velocities: a least-squares line through the observations this recent
  int window_samples = 8;            // and at most this many of them
  double forget_after_s = 0.5;       // an object unseen this long leaves its slot
  // An object seen before but missing from a frame set (occluded, or its mask lost) stays, its box
  // grown on every side by this speed x the time since it was seen: wherever it went, it is inside.
  double object_speed_max_mps = 0.5;
  bool estimate_velocity = true;     // false: every velocity 0 (the negative control of the tests)
};

// What one update did.
struct TrackerUpdate {
  bool accepted = true;  // false: capture time not after the previous one (out of order, or repeated)
  int seen = 0;          // boxes of this frame set placed in a slot
  int held = 0;          // objects missing from it, kept grown
  int started = 0;       // new tracks
  int forgotten = 0;     // tracks that left their slot
  // boxes without a free slot: not in the snapshot, whose `untracked` says so, and the filter
  // brakes (raise TrackerOptions::capacity)
  int overflow = 0;
};

// The signed permutation of `R`'s columns (a rotation, determinant +1) closest to `R_reference`
// (largest trace of R_reference^T R'), with `size_m` permuted alike: the same box, its axes in the
// order and direction of the reference. A box fitter is free to return any of these 24; picking
// the one nearest the previous frame's keeps the axes from jumping. Ties keep the earliest
// candidate in a fixed order, so the result is deterministic.
void alignAxes(const Eigen::Matrix3d& R_reference, Eigen::Matrix3d* R_base_box, Eigen::Vector3d* size_m);

class BoxTracker {
 public:
  explicit BoxTracker(const TrackerOptions& options);

  const TrackerOptions& options() const { return options_; }

  // One frame set's boxes (each with its object id; ids must be unique) captured at
  // capture_time_s. Writes every slot of *snapshot (resized to the capacity if it has another
  // size), its capture time and `sequence`. A capture time not after the last accepted one
  // changes nothing and returns accepted = false.
  TrackerUpdate update(const std::vector<constraints::Box>& boxes, double capture_time_s, long long sequence,
                       constraints::ConstraintSnapshot* snapshot);

  // Where every tracked object can be at time_s: its box as last seen, grown on every side by
  // object_speed_max_mps x the time since (the bound held boxes get). Clears *boxes first.
  void reachable(double time_s, std::vector<constraints::LiveBox>* boxes) const;

 private:
  struct Observation {
    double t = 0;
    Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  };
  struct Track {
    bool active = false;
    long long id = -1;
    double last_seen_s = 0;
    constraints::LiveBox box;         // as last seen (axes aligned with the track)
    std::vector<Observation> history;  // ring of window_samples entries
    int count = 0, head = 0;           // entries used, next to write
  };
  void observe(Track* track, const constraints::Box& box, double t);
  void estimateVelocity(Track* track) const;
  constraints::LiveBox grown(const Track& track, double time_s) const;

  TrackerOptions options_;
  std::vector<Track> tracks_;  // one per slot
  std::vector<char> seen_;     // per slot: in the current update
  bool any_ = false;
  double last_time_s_ = 0;
};

}  // namespace tangent::live
