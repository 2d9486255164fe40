#pragma once
// The scene pipeline: views (depth + instance masks + cameras) -> per-object fused clouds in the
// base frame -> table plane -> minimum oriented boxes -> constraint set (constraints/README.md#constraint-set).
// Each stage is a function that can be tested alone; runScenePipeline chains them.
// Frames: points are in the scene's base frame (SceneCamera::model.T_base_camera maps camera
// points into it); metres throughout.

#include <Eigen/Core>

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "tangent/constraints/constraint_set.hpp"
#include "tangent/core/diagnostic.hpp"
#include "tangent/perception/images.hpp"
#include "tangent/perception/oriented_box.hpp"
#include "tangent/perception/scene_description.hpp"

namespace tangent::perception {

struct PipelineOptions {
  // pixel rejection before lifting
  // masks shrink by this many pixels: SAM2 masks are a pixel off at edges; depth mixing at edges
  // is caught by the discontinuity test below, so more erosion only shrinks silhouettes
  int erode_px = 1;
  double depth_min_m = 0.1;            // measurements outside [min, max] are dropped
  double depth_max_m = 6.0;
  // a pixel whose depth differs from a 4-neighbour by more than abs + rel * z is a flying pixel
  double discontinuity_abs_m = 0.01;
  double discontinuity_rel = 0.02;
  // object depths are replaced by the median of the same object's valid depths in a
  // (2r+1) x (2r+1) window: sensor noise (which grows with z^2) otherwise sets the box extents,
  // because a box must hold its most extreme inliers (0: off)
  int depth_median_px = 3;
  // cloud cleaning
  double voxel_m = 0.004;              // voxel-grid size for each fused object (0: off)
  int outlier_neighbours = 16;         // statistical outlier removal: k neighbours (0: off)
  double outlier_stddev = 2.5;         //   and the mean-distance threshold in standard deviations
  std::size_t min_points = 50;         // fewer fused points: the object is skipped with a warning
  // table plane: RANSAC on the points outside every mask, unless given
  bool detect_plane = true;
  std::optional<constraints::Plane> table;  // use this plane instead of detecting one
  double plane_threshold_m = 0.008;
  int background_stride_px = 3;        // lift every n-th background pixel for the plane fit
  // boxes
  BoxMethod box_method = BoxMethod::kMinVolume;
  double min_thickness_m = 0.01;
  // support completion: an object whose lowest point is within this of the table is extended
  // down to the table (its bottom is never seen); so is one seen higher up when no view saw free
  // space between it and the table (only its top was visible: it may stand on the table)
  bool support_completion = true;
  double support_gap_m = 0.03;
  double free_space_fraction = 0.5;    // share of the gap samples seen free that means "hovering"
  // constraint set
  double clearance_m = 0.02;           // the constraint set's top-level margin
  std::optional<constraints::Workspace> workspace;
  std::string source_scene;            // written under source.scene
  // threads for the views, the objects' cleaning and their boxes (0: one per core); each thread
  // computes whole views or objects, so the result is the same for every count
  int threads = 0;
};

// One view lifted into the base frame, split by instance id.
struct LiftedView {
  std::size_t camera_index = 0;
  std::vector<std::uint32_t> ids;          // every id in the mask, sorted, without 0
  std::vector<Eigen::Matrix3Xd> points;    // points[i]: the points of ids[i] (may be empty)
  std::vector<std::size_t> mask_pixels;    // mask_pixels[i]: pixels of ids[i] in the mask
  Eigen::Matrix3Xd background;             // sub-sampled points outside every mask
  std::size_t rejected_range = 0, rejected_edge = 0, rejected_flying = 0;
};

struct ObjectCloud {
  std::uint32_t id = 0;
  std::string name;
  ObjectRole role = ObjectRole::kObstacle;
  double margin_m = 0.0;
  Eigen::Matrix3Xd points_base;            // fused; after cleanCloud, the inlier points
  Eigen::Matrix3Xd fit_points;             // after cleanCloud: one centroid per kept voxel
  std::vector<std::size_t> views;          // camera indices that contributed points
  std::size_t raw_points = 0;              // before cleaning
  std::size_t mask_pixels = 0;             // over all views
};

struct BoxFit {
  std::uint32_t id = 0;
  std::string name;
  OrientedBox box;                         // margin included
  BoxMethod method = BoxMethod::kMinVolume;
  bool completed = false;                  // extended down to the table
  double gap_to_table_m = 0.0;             // lowest point above the table before completion
  bool support_occluded = false;           // completed because no view saw free space below it
  std::size_t points = 0;
  std::size_t views = 0;
};

struct StageTimes {
  double lift_ms = 0, fuse_ms = 0, clean_ms = 0, plane_ms = 0, boxes_ms = 0;
};

struct SceneResult {
  constraints::ConstraintSet constraints;
  std::vector<ObjectCloud> clouds;         // every object with points (targets and ignored too)
  std::vector<BoxFit> fits;                // the boxes written, in constraint-set order
  std::optional<constraints::Plane> table;
  std::size_t table_inliers = 0;
  std::vector<std::string> warnings;
  StageTimes times;
};

// Lift the masked pixels of one view into the base frame (undistorting pixel coordinates),
// rejecting eroded edges, out-of-range depths and flying pixels.
LiftedView liftView(const SceneCamera& camera, const View& view, const PipelineOptions& options);

// Gather each id's points over all views (SAM2 video tracking gives the same id in every view).
std::vector<ObjectCloud> fuseObjects(const SceneDescription& scene, const std::vector<LiftedView>& views);

// Voxel down-sampling and statistical outlier removal (on the voxel centroids), in place: points_base
// keeps the raw points of the kept voxels, fit_points the kept centroids.
void cleanCloud(ObjectCloud* cloud, const PipelineOptions& options);

// The dominant plane of `points` (RANSAC + least-squares refit), its normal turned towards
// `viewpoint_base` (the side the cameras are on). Error when there are too few points or inliers.
Result<constraints::Plane> detectPlane(const Eigen::Ref<const Eigen::Matrix3Xd>& points,
                                       const Eigen::Vector3d& viewpoint_base, const PipelineOptions& options,
                                       std::size_t* inliers = nullptr);

// The share of sample points in the gap between the cloud's lowest point and the table that some
// view saw through (measured depth beyond the sample, and not this object): free space. 0 when
// no sample projects into any view.
double freeSpaceBelow(const ObjectCloud& cloud, const constraints::Plane& table, const SceneDescription& scene,
                      const std::vector<View>& views);

// The box of one cleaned cloud: fitted to the centroids, then grown along its own axes until it
// holds every inlier point; support completion against `table` when it applies (gap within
// support_gap_m, or `support_occluded`); the object's margin added last.
Result<BoxFit> fitObjectBox(const ObjectCloud& cloud, const std::optional<constraints::Plane>& table,
                            const PipelineOptions& options, bool support_occluded = false);

// Progress of the loading stage: (done, total, what).
using Progress = std::function<void(std::size_t, std::size_t, const std::string&)>;

// All views of the scene (every camera at every frame), loaded, with the errors of every view.
Result<std::vector<View>> loadViews(const SceneDescription& scene, const Progress& progress = {});

// Views -> constraint set. Errors: no views, a view whose camera is invalid, nothing usable.
Result<SceneResult> runScenePipeline(const SceneDescription& scene, const std::vector<View>& views,
                                     const PipelineOptions& options);

}  // namespace tangent::perception
