#include "tangent/live/live_perception.hpp"

#include <chrono>
#include <cmath>
#include <climits>
#include <cstdio>

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace tangent::live {

const char* toString(FrameOutcome::Kind kind) {
  switch (kind) {
    case FrameOutcome::Kind::kPublished: return "published";
    case FrameOutcome::Kind::kOutOfOrder: return "out of order";
    case FrameOutcome::Kind::kNoCameras: return "no cameras";
    case FrameOutcome::Kind::kPipelineFailed: return "pipeline failed";
  }
  return "?";
}

namespace {
// under a sanitizer its allocator serves malloc, not glibc's, and mallopt changes nothing
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitizerAllocator = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
constexpr bool kSanitizerAllocator = true;
#else
constexpr bool kSanitizerAllocator = false;
#endif
#else
constexpr bool kSanitizerAllocator = false;
#endif
}  // namespace

bool retainFreedMemory() {
  if (kSanitizerAllocator) return false;
#if defined(__GLIBC__)
  // mallopt returns 1 on success
  return mallopt(M_MMAP_MAX, 0) == 1 && mallopt(M_TRIM_THRESHOLD, INT_MAX) == 1;
#else
  return false;
#endif
}

Result<LivePerception> LivePerception::create(const perception::SceneDescription& scene, const LiveOptions& options) {
  Diagnostics errors = perception::checkPipelineOptions(options.pipeline);
  for (auto& e : errors) e.key = "pipeline." + e.key;
  auto fail = [&](const char* key, const std::string& message) { errors.push_back({"", 0, 0, key, message}); };
  if (scene.cameras.empty()) fail("scene", "has no cameras");
  if (!(std::isfinite(options.sync_tolerance_s) && options.sync_tolerance_s >= 0))
    fail("sync_tolerance_s", "must be finite and >= 0");
  if (!(std::isfinite(options.pose_jump_m) && options.pose_jump_m > 0)) fail("pose_jump_m", "must be finite and > 0");
  if (!(std::isfinite(options.pose_jump_rad) && options.pose_jump_rad > 0)) fail("pose_jump_rad", "must be finite and > 0");
  const TrackerOptions& t = options.tracker;
  if (t.capacity < 1) fail("tracker.capacity", "must be >= 1");
  if (!(std::isfinite(t.velocity_window_s) && t.velocity_window_s > 0)) fail("tracker.velocity_window_s", "must be finite and > 0");
  if (!(std::isfinite(t.forget_after_s) && t.forget_after_s >= 0)) fail("tracker.forget_after_s", "must be finite and >= 0");
  if (!(std::isfinite(t.object_speed_max_mps) && t.object_speed_max_mps >= 0))
    fail("tracker.object_speed_max_mps", "must be finite and >= 0");
  if (!errors.empty()) return errors;
  if (options.retain_freed_memory) retainFreedMemory();
  LivePerception live(scene, options);
  live.last_pose_.assign(scene.cameras.size(), std::nullopt);
  live.cache_ = perception::makePipelineCache(scene);
  return live;
}

FrameOutcome LivePerception::process(FrameSet frames, constraints::ConstraintSnapshot* snapshot) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  FrameOutcome out;
  auto name = [&](std::size_t camera) {
    return camera < scene_.cameras.size() ? scene_.cameras[camera].model.name : "camera " + std::to_string(camera);
  };
  // the newest capture time sets the set's time; cameras too far behind it are late
  double newest = -INFINITY;
  for (const auto& c : frames.cameras)
    if (std::isfinite(c.stamp_s)) newest = std::max(newest, c.stamp_s);
  perception::SceneDescription scene = scene_;
  scene.frames = {"live"};
  scene.timestamps_file.clear();
  scene.stamps_s.clear();
  std::vector<perception::View> views;
  std::vector<char> taken(scene_.cameras.size(), 0);
  double oldest = INFINITY;
  char buffer[96];
  for (auto& c : frames.cameras) {
    const std::size_t cam = c.view.camera_index;
    if (cam >= scene_.cameras.size() || taken[cam]) {
      out.dropped.push_back(name(cam) + ": " + (cam >= scene_.cameras.size() ? "not a scene camera" : "sent twice"));
      continue;
    }
    if (!std::isfinite(c.stamp_s)) {
      out.dropped.push_back(name(cam) + ": capture time not finite");
      continue;
    }
    if (newest - c.stamp_s > options_.sync_tolerance_s) {
      std::snprintf(buffer, sizeof buffer, ": %.0f ms late", 1e3 * (newest - c.stamp_s));
      out.dropped.push_back(name(cam) + buffer);
      continue;
    }
    if (c.T_base_camera) {
      const Eigen::Isometry3d& T = *c.T_base_camera;
      if (!T.matrix().allFinite()) {
        out.dropped.push_back(name(cam) + ": pose not finite");
        continue;
      }
      // the pose is taken as the camera's from now on either way: a camera that was really moved
      // is back in the next set
      const std::optional<Eigen::Isometry3d> last = last_pose_[cam];
      last_pose_[cam] = T;
      if (last) {
        const double moved = (T.translation() - last->translation()).norm();
        const double turned = Eigen::AngleAxisd(last->linear().transpose() * T.linear()).angle();
        if (moved > options_.pose_jump_m || turned > options_.pose_jump_rad) {
          std::snprintf(buffer, sizeof buffer, ": pose jumped %.3f m, %.3f rad", moved, turned);
          out.dropped.push_back(name(cam) + buffer);
          continue;
        }
      }
      scene.cameras[cam].model.T_base_camera = T;
    }
    taken[cam] = 1;
    oldest = std::min(oldest, c.stamp_s);
    c.view.frame = "live";
    views.push_back(std::move(c.view));
  }
  out.capture_time_s = std::isfinite(oldest) ? oldest : 0;
  if (views.empty()) {
    out.kind = FrameOutcome::Kind::kNoCameras;
    return out;
  }
  if (any_ && !(oldest > last_capture_s_)) {
    out.kind = FrameOutcome::Kind::kOutOfOrder;
    return out;
  }
  // where each tracked object can be now (BoxTracker::reachable): the visual hulls' regions
  cache_.regions.clear();
  if (options_.bound_hulls_by_tracks) {
    std::vector<constraints::LiveBox> reachable;
    tracker_.reachable(oldest, &reachable);
    for (const auto& box : reachable) {
      perception::OrientedBox region;
      region.center_base = box.center_m;
      region.R_base_box = box.R_base_box;
      region.size_m = box.size_m;
      cache_.regions.emplace_back(static_cast<std::uint32_t>(box.id), region);
    }
  }
  auto result = perception::runScenePipeline(scene, views, options_.pipeline, &cache_);
  out.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  if (!result) {
    out.kind = FrameOutcome::Kind::kPipelineFailed;
    out.error = result.message();
    return out;
  }
  out.times = result->times;
  if (!static_ && result->table) {
    // the table is found once: a hand or a moving box must not tilt it later, and the plane
    // search is the pipeline's most expensive stage on a clean frame
    constraints::ConstraintSet s = result->constraints;
    s.boxes.clear();
    static_ = std::move(s);
    options_.pipeline.table = result->table;
    options_.pipeline.detect_plane = false;
  }
  out.tracker = tracker_.update(result->constraints.boxes, oldest, frames.sequence, snapshot);
  // the next set's boxes keep these orientations where they fit as well (PipelineOptions::orientation_keep)
  cache_.orientations.clear();
  for (const auto& box : snapshot->boxes)
    if (box.active && box.id >= 0) cache_.orientations.emplace_back(static_cast<std::uint32_t>(box.id), box.R_base_box);
  if (!out.tracker.accepted) {
    out.kind = FrameOutcome::Kind::kOutOfOrder;
    return out;
  }
  any_ = true;
  last_capture_s_ = oldest;
  out.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return out;
}

}  // namespace tangent::live
