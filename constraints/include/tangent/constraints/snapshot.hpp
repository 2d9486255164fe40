#pragma once
// What live perception hands to the filter (constraints/README.md#live-boxes-and-stale-perception):
// the newest tracked obstacle boxes with the capture time of the frames they were seen in. A plain
// value of fixed capacity, so that it can live in a TripleBuffer slot and be copied into the
// filter's rows without allocating.

#include <Eigen/Core>

#include <vector>

namespace tangent::constraints {

// One slot of live obstacle rows. A slot keeps its tracked object (perception assigns an object to
// a slot while it is seen); an object that is gone leaves its slot inactive, and its rows are off
// (k far below zero, no gradient) rather than removed, so that the row count never changes.
struct LiveBox {
  bool active = false;
  long long id = -1;  // perception's object id (masks), for status messages
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_base_box = Eigen::Matrix3d::Identity();  // columns are the box axes
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();          // full edge lengths
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();    // of the centre, base frame
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  // about the centre
};

// Why a snapshot is refused: the first problem found, or kOk.
enum class SnapshotProblem { kOk, kCapacity, kNotFinite, kNegativeSize, kNotARotation };
const char* toString(SnapshotProblem problem);  // "ok", "wrong box count", "not finite", ...
// An inactive box is always fine; an active one needs finite values, sizes >= 0 and R_base_box a
// rotation (orthonormal within 1e-6, determinant +1).
SnapshotProblem check(const LiveBox& box);

struct ConstraintSnapshot {
  ConstraintSnapshot() = default;
  explicit ConstraintSnapshot(int box_capacity) : boxes(static_cast<std::size_t>(box_capacity)) {}

  // seconds on the control clock: when the frames the boxes come from were captured (the oldest
  // camera of the frame set), not when perception finished
  double capture_time_s = 0;
  long long sequence = -1;     // frame set index; -1: nothing perceived yet
  // obstacles perceived that found no free slot (more than the capacity): in no row, so the
  // filter brakes while this is not 0 (constraints/README.md#live-boxes-and-stale-perception)
  int untracked = 0;
  std::vector<LiveBox> boxes;  // one per slot; the size is the capacity and never changes
};

}  // namespace tangent::constraints
