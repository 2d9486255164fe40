#pragma once
// The scene pipeline: views (depth + instance masks + cameras) -> per-object fused clouds in the
// base frame -> table plane -> minimum oriented boxes -> constraint set (constraints/README.md#constraint-set).
// Each stage is a function that can be tested alone; runScenePipeline chains them.
// Frames: points are in the scene's base frame (SceneCamera::model.T_base_camera maps camera
// points into it); metres throughout.

#include <Eigen/Core>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <memory>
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
  // object pixels are lifted at every n-th column of every n-th row. 1 (tangent scene): all of
  // them. The clouds are thinned to one centroid per voxel_m anyway, and a pixel at 1 m spans
  // about a millimetre on a 1280-wide camera, so 2 (tangent live) still puts several samples in
  // each 4 mm voxel per view for a quarter of the work; silhouettes, mask counts and depth
  // shares still use every pixel (perception/README.md#sampled-object-pixels)
  int object_stride_px = 1;
  // with object_stride_px > 1, pixels within this of the erosion band (within erode_px +
  // object_border_px of an id change) are lifted whatever their column and row: the points that
  // set a box's extent lie at the silhouette, where the surface turns away, and sampled every
  // other pixel there the bundled cylinders' boxes missed up to 1.2 mm of their surface
  int object_border_px = 1;
  double depth_min_m = 0.1;            // measurements outside [min, max] are dropped
  double depth_max_m = 6.0;
  // a pixel whose depth differs from a 4-neighbour by more than abs + rel * z is a flying pixel
  double discontinuity_abs_m = 0.01;
  double discontinuity_rel = 0.02;
  // object depths are replaced by the median of the same object's valid depths in a
  // (2r+1) x (2r+1) window: sensor noise (which grows with z^2) otherwise sets the box extents,
  // because a box must hold its most extreme inliers (0: off)
  int depth_median_px = 3;
  // multi-view consistency: a point of object X lifted in one view is dropped when another
  // camera's view contradicts it (perception/README.md#views-must-agree): its pixel there is not
  // X's (within consistency_mask_px) and holds a surface at or beyond the point's depth, less
  // consistency_depth_abs_m + consistency_depth_rel * z (nearer is an occluder: no evidence)
  bool multiview_consistency = true;
  int consistency_mask_px = 4;         // X's mask tolerance: calibration and depth noise move points
  double consistency_depth_abs_m = 0.01;
  double consistency_depth_rel = 0.01;
  // object points below this height above the table plane are the table's: a mask's bleed onto
  // it, or the table seen through a transparent object (nothing stands under it; an object
  // standing on it is completed down to it anyway)
  double table_band_m = 0.005;
  // objects that only one camera sees: keep the nearest depth cluster (cells of this size,
  // 26-connected; clusters of fewer than cluster_min_share of the points are not candidates)
  double cluster_cell_m = 0.02;
  double cluster_min_share = 0.1;
  // an object whose share of mask pixels with a valid, consistent depth is below this is
  // bounded by the visual hull of its masks instead of its points (transparent, dark, specular)
  double min_depth_share = 0.3;
  int hull_mask_px = 2;                // masks dilated by this for the viewing cones
  double hull_step_m = 0.004;          // sample spacing along the rays
  int hull_stride_px = 2;              // every n-th mask pixel (in u and v) casts a ray
  // every box grows until its projection covers the object's uneroded mask in every view
  bool silhouette_cover = true;
  int silhouette_min_component_px = 20;  // mask specks smaller than this do not grow boxes
  // the masks are covered grown by this (pixels): a mask edge is a pixel off (SAM2) and so is a
  // camera's pose (calibration), and either moves a silhouette ray into the object
  double silhouette_dilate_px = 1.0;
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
  // with a previous orientation for an object (PipelineCache::orientations), its box keeps it when
  // the box of its points in that orientation is at most this much larger than the smallest (a
  // share): many orientations fit a can alike and the smallest follows the noise, 12 degrees on
  // the bundled moving scene when a box passing in front hid part of the can (its box in the old
  // orientation was then 5-6 % larger). At 10 % a cuboid's box lags at most about 2 degrees
  // behind a turn before it follows; either way it holds every point.
  double orientation_keep = 0.1;
  double min_thickness_m = 0.01;
  // support completion: an object whose lowest point is within this of the table is extended
  // down to the table (its bottom is never seen); so is one seen higher up when no view saw free
  // space between it and the table (only its top was visible: it may stand on the table)
  bool support_completion = true;
  double support_gap_m = 0.03;
  double free_space_fraction = 0.5;    // share of the gap samples seen free that means "hovering"
  // a completed box reaches this far into the table: the plane is fitted to noisy points and is
  // good to about a millimetre, and a box that reaches into the table costs the robot nothing
  double support_depth_m = 0.001;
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
  // weights[i][c]: the mask pixels point c of ids[i] stands for (1 without a stride; with one,
  // about its square on the sampled columns and rows, 1 in the ring at the edge): what the
  // depth shares count (DepthShares::consistent_points)
  std::vector<std::vector<float>> weights;
  // sub-sampled points outside every mask, for the plane search: none when there is none
  // (options.table given, or detect_plane false)
  Eigen::Matrix3Xd background;
  std::size_t rejected_range = 0, rejected_edge = 0, rejected_flying = 0;
};

// Per object: its mask pixels over all views and the share of them with a valid depth, and with a
// valid depth no other view contradicted (what decides points vs visual hull).
struct DepthShares {
  std::size_t mask_pixels = 0;
  std::size_t valid_pixels = 0;       // depth in range
  std::size_t consistent_points = 0;  // lifted and kept by the consistency test, the table and clustering
  double valid() const { return mask_pixels ? static_cast<double>(valid_pixels) / static_cast<double>(mask_pixels) : 0.0; }
  double consistent() const {
    return mask_pixels ? std::min(1.0, static_cast<double>(consistent_points) / static_cast<double>(mask_pixels)) : 0.0;
  }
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
  // per point of points_base until cleaning: LiftedView::weights (empty after cleanCloud)
  std::vector<float> weights;
  DepthShares shares;                      // mask pixels, valid and consistent depths
  std::size_t cameras_seeing = 0;          // cameras whose masks hold the object
};

// Points of one object lifted in view `from` that view `by` contradicted.
struct ConsistencyRejections {
  std::uint32_t id = 0;
  std::size_t from_camera = 0, by_camera = 0;  // camera indices
  std::size_t points = 0;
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
  constraints::BoxSource source;           // how it was made (written under the box's `source`)
  double silhouette_growth_m = 0.0;        // the most any side moved to cover the masks
};

struct StageTimes {
  double lift_ms = 0, consistency_ms = 0, fuse_ms = 0, clean_ms = 0, plane_ms = 0, boxes_ms = 0;
  double hull_ms = 0, silhouette_ms = 0;
};

struct SceneResult {
  constraints::ConstraintSet constraints;
  std::vector<ObjectCloud> clouds;         // every object with points (targets and ignored too)
  std::vector<BoxFit> fits;                // the boxes written, in constraint-set order
  std::optional<constraints::Plane> table;
  std::size_t table_inliers = 0;
  std::vector<std::string> warnings;
  std::vector<ConsistencyRejections> rejections;  // non-zero pairs, by id, from, by
  std::vector<std::string> camera_names;           // scene.cameras' names, by camera index
  StageTimes times;
};

// One camera's undistorted ray (x/z, y/z) for every pixel: lifting a pixel through a distorted
// model is then a multiply instead of an iterative undistortion, with the same result to the bit.
// Building one costs about what lifting every pixel once does, so it pays only over many frames
// of one camera (live mode).
struct RayTable {
  calib::CameraModel intrinsics;    // the model it was built for (its pose plays no part)
  std::vector<Eigen::Vector2d> xy;  // row-major, width x height; NaN where the model has no ray
  // the same size, K, distortion model and coefficients
  bool matches(const calib::CameraModel& model) const;
};
std::shared_ptr<const RayTable> makeRayTable(const calib::CameraModel& model);

// What runScenePipeline can reuse from one frame set of a scene to the next.
struct PipelineCache {
  // by camera index; null (or a table that does not match the camera): lifted through the model
  std::vector<std::shared_ptr<const RayTable>> rays;
  // by object id, the orientation its box had in the previous frame set (live mode's tracker);
  // see PipelineOptions::orientation_keep
  std::vector<std::pair<std::uint32_t, Eigen::Matrix3d>> orientations;
  // by object id, a region that holds the object in this frame set (live mode: its tracked box,
  // grown by the furthest the object can have moved since it was seen). An object bounded by its
  // visual hull is bounded by the hull's part inside this region: when the arm hides all but a
  // sliver of an object from the one camera that sees it, the hull alone is the sliver's cone
  // down to the table, a box along the arm. Without samples inside, the whole hull is used (the
  // object moved faster than assumed).
  std::vector<std::pair<std::uint32_t, OrientedBox>> regions;
};
// Ray tables for the scene's distorted cameras (a pinhole's closed form is as fast as a table).
PipelineCache makePipelineCache(const SceneDescription& scene);

// Lift the masked pixels of one view into the base frame (undistorting pixel coordinates),
// rejecting eroded edges, out-of-range depths and flying pixels.
// With `rays` (a table that matches the camera), through the table: the same points.
LiftedView liftView(const SceneCamera& camera, const View& view, const PipelineOptions& options,
                    const RayTable* rays = nullptr);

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
// support_gap_m, or `support_occluded`); the object's margin added last. With `R_hint`, the box
// keeps that orientation where it fits as well (PipelineOptions::orientation_keep).
Result<BoxFit> fitObjectBox(const ObjectCloud& cloud, const std::optional<constraints::Plane>& table,
                            const PipelineOptions& options, bool support_occluded = false,
                            const Eigen::Matrix3d* R_hint = nullptr);

// Progress of the loading stage: (done, total, what).
using Progress = std::function<void(std::size_t, std::size_t, const std::string&)>;

// All views of the scene (every camera at every frame), loaded, with the errors of every view.
Result<std::vector<View>> loadViews(const SceneDescription& scene, const Progress& progress = {});

// Every option that is NaN, infinite where a number is meant, or out of its range (a negative
// size, a share outside [0, 1], depth_max_m <= depth_min_m, a table normal that is not unit
// length, a workspace with min > max): one diagnostic each, its key the option's name.
Diagnostics checkPipelineOptions(const PipelineOptions& options);

// Views -> constraint set. Errors: bad options (checkPipelineOptions), no views, a view whose
// camera is invalid, nothing usable. `cache` (optional) gives ray tables.
Result<SceneResult> runScenePipeline(const SceneDescription& scene, const std::vector<View>& views,
                                     const PipelineOptions& options, const PipelineCache* cache = nullptr);

}  // namespace tangent::perception
