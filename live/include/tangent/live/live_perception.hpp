#pragma once
// Perception in the loop (live/README.md#perception-in-the-loop): one frame set (a view per
// camera, each with its capture time and, for wrist cameras, its pose) → the scene pipeline →
// the tracker → a ConstraintSnapshot. Runs on the perception thread; the filter never calls it.

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

#include "tangent/constraints/constraint_set.hpp"
#include "tangent/constraints/snapshot.hpp"
#include "tangent/core/diagnostic.hpp"
#include "tangent/live/tracker.hpp"
#include "tangent/perception/images.hpp"
#include "tangent/perception/pipeline.hpp"
#include "tangent/perception/scene_description.hpp"

namespace tangent::live {

// One camera's images at one capture time.
struct CameraFrame {
  perception::View view;  // view.camera_index names the scene camera
  double stamp_s = 0;     // capture time, seconds on the control clock
  // a camera that moves (on the wrist): its pose at stamp_s; empty: the scene's T_base_camera
  std::optional<Eigen::Isometry3d> T_base_camera;
};

struct FrameSet {
  long long sequence = -1;
  std::vector<CameraFrame> cameras;  // any order, at most one per scene camera
};

struct LiveOptions {
  // tangent scene's options, but object pixels sampled every other column and row
  // (PipelineOptions::object_stride_px): a quarter of the lifting for boxes within a millimetre
  perception::PipelineOptions pipeline = [] {
    perception::PipelineOptions o;
    o.object_stride_px = 2;
    return o;
  }();
  TrackerOptions tracker;
  // cameras whose capture time is older than the newest camera's by more than this are dropped
  // from the set (a late camera is not waited for)
  double sync_tolerance_s = 0.02;
  // a moving camera whose pose changed by more than this since its last frame is dropped from the
  // set: at 30 Hz a wrist camera moves millimetres per frame, so a jump is a calibration or
  // time-stamping fault, and its points would land in the wrong place
  double pose_jump_m = 0.05;
  double pose_jump_rad = 0.2;
  // an object bounded by its visual hull (depth missing or wrong) is bounded by the hull's part
  // inside its tracked box grown by TrackerOptions::object_speed_max_mps x the time since the last
  // frame set (PipelineCache::regions); false: by the whole hull (the tests' negative control)
  bool bound_hulls_by_tracks = true;
  // create() calls retainFreedMemory() (process-wide; see there)
  bool retain_freed_memory = true;
};

// Keeps memory that is freed in the process for its next allocation (glibc: no mmap for large
// blocks, no trimming of the heap). A frame set allocates and frees tens of megabytes (images,
// clouds, masks); by default glibc hands large blocks back to the kernel at free(), so every frame
// set faulted its pages in again, a third of the time of a 3x1280x720 set
// (tests/benchmarks/live_benchmark.cpp). Process-wide and not undone: it is for a process that
// runs live mode; the memory kept is the peak of one frame set. Returns false where it has no
// effect (not glibc, or a sanitizer's allocator).
bool retainFreedMemory();

// What happened to one frame set, for the live log and the tests.
struct FrameOutcome {
  enum class Kind {
    kPublished,    // a new snapshot was written
    kOutOfOrder,   // capture time not after the last published one (frozen or reordered frames)
    kNoCameras,    // nothing usable left after dropping cameras
    kPipelineFailed,  // the pipeline found nothing usable (a burst of invalid depth, say)
  };
  Kind kind = Kind::kPublished;
  double capture_time_s = 0;         // the oldest camera kept
  std::vector<std::string> dropped;  // "left: 35 ms late", "wrist: pose jumped 0.21 m"
  std::string error;                 // kPipelineFailed: the pipeline's message
  TrackerUpdate tracker;
  perception::StageTimes times;
  double total_ms = 0;
};
const char* toString(FrameOutcome::Kind kind);  // "published", "out of order", ...

class LivePerception {
 public:
  // The scene gives the cameras (intrinsics, fixed poses) and the object roles; its frames are
  // not used. Errors: bad pipeline options, a scene without cameras, non-finite live options.
  static Result<LivePerception> create(const perception::SceneDescription& scene, const LiveOptions& options);

  // One frame set → *snapshot (its capacity: options.tracker.capacity). On any outcome other than
  // kPublished the snapshot is left as it was: the filter keeps the previous one, which ages.
  // Taken by value: the images move into the pipeline rather than being copied.
  FrameOutcome process(FrameSet frames, constraints::ConstraintSnapshot* snapshot);

  // The table plane and workspace of the first frame set that had them (the static part of the
  // constraints: the filter's file rows); nullopt until then. Boxes are not included.
  const std::optional<constraints::ConstraintSet>& staticConstraints() const { return static_; }
  const perception::SceneDescription& scene() const { return scene_; }

 private:
  LivePerception(perception::SceneDescription scene, LiveOptions options)
      : scene_(std::move(scene)), options_(std::move(options)), tracker_(options_.tracker) {}

  perception::SceneDescription scene_;
  LiveOptions options_;
  BoxTracker tracker_;
  std::optional<constraints::ConstraintSet> static_;
  perception::PipelineCache cache_;  // the cameras' ray tables, built once
  std::vector<std::optional<Eigen::Isometry3d>> last_pose_;  // per camera, moving cameras only
  bool any_ = false;
  double last_capture_s_ = 0;
};

}  // namespace tangent::live
