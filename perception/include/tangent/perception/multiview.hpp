#pragma once
// What the views say about each other (perception/README.md#views-must-agree): the consistency
// test that drops points another camera contradicts, the visual hull of objects whose depth is
// missing or wrong, and the growth of a box until it covers the object's silhouettes.
// Frames: base-frame points; each view's camera is scene.cameras[view.camera_index].model.

#include <Eigen/Core>

#include <cstdint>
#include <optional>
#include <vector>

#include "tangent/constraints/constraint_set.hpp"
#include "tangent/perception/images.hpp"
#include "tangent/perception/oriented_box.hpp"
#include "tangent/perception/pipeline.hpp"
#include "tangent/perception/scene_description.hpp"

namespace tangent::perception {

// What one view says about a base-frame point that object `id` claims.
enum class ViewVerdict {
  kNoInformation,  // behind the camera, outside the image, or no depth at its pixel
  kInMask,         // the pixel (or one within consistency_mask_px) is the object's
  kOccluded,       // something nearer than the point is seen there: the view cannot tell
  kContradicted,   // the view sees free space through the point, or another surface at its depth
};
const char* toString(ViewVerdict verdict);

ViewVerdict viewVerdict(const calib::CameraModel& camera, const View& view, std::uint32_t id,
                        const Eigen::Vector3d& p_base, const PipelineOptions& options);

// Drops, in place, every point of lifted[i] (lifted from views[i]) that a view of another camera
// contradicts; returns the rejections per object and (from, by) camera pair, non-zero only.
std::vector<ConsistencyRejections> enforceConsistency(const SceneDescription& scene, const std::vector<View>& views,
                                                      std::vector<LiftedView>* lifted, const PipelineOptions& options);



// Keeps the points of `cloud` (seen by one camera, `camera`) in the cluster nearest that camera:
// cells of cluster_cell_m, 26-connected; candidates hold at least cluster_min_share of the points.
// Returns how many points went.
std::size_t keepNearestCluster(ObjectCloud* cloud, const calib::CameraModel& camera, const PipelineOptions& options);

struct HullResult {
  // The ends of the hull's runs: along each ray, a run of consecutive samples inside every
  // view's viewing cone, above the table. Every sample lies between the two ends of its run,
  // so a box (or the convex hull) around these holds the whole sampled hull.
  Eigen::Matrix3Xd samples_base;
  std::size_t constraining_cameras = 0;  // cameras whose masks hold the object
};

// Each id's bounding rectangle and pixel count in one mask, found in one pass over it: the
// silhouette and hull stages need them for every object in every view, and a pass per object
// and view was a fifth of live perception's time.
struct MaskRegion {
  std::uint32_t id = 0;
  int u0 = 0, v0 = 0, u1 = -1, v1 = -1;  // inclusive pixel rectangle
  std::size_t pixels = 0;
  std::size_t valid_pixels = 0;  // regionsWithDepths: of them, depths in range (else 0)
};
std::vector<MaskRegion> maskRegions(const InstanceMask& mask);  // by id, ascending, without 0
// The same, with each id's pixels whose depth lies in [depth_min_m, depth_max_m] counted in the
// same pass (the pipeline scans each mask once for its lifting, its depth shares and these).
std::vector<MaskRegion> regionsWithDepths(const View& view, const PipelineOptions& options);
// maskRegions of every view, by position in `views`; what the two functions below may be given
using ViewRegions = std::vector<std::vector<MaskRegion>>;

// Mask pixels and pixels with a depth in range, per id, over all views (consistent_points left 0).
std::vector<std::pair<std::uint32_t, DepthShares>> countMaskDepths(const std::vector<View>& views,
                                                                   const PipelineOptions& options);
// The same from regionsWithDepths of every view.
std::vector<std::pair<std::uint32_t, DepthShares>> mergeDepthShares(const ViewRegions& regions);

// The visual hull of object `id`: samples along the rays of its (dilated) mask in the view with
// the most mask pixels, kept where no other view contradicts them (the cone test of viewVerdict
// on hull_mask_px-dilated masks), between depth_min_m and support_depth_m into the table plane,
// inside `workspace`.
// A ray stops where its own view measured a depth that another view contradicts (the surface
// seen through the object is behind it). `within` (optional): a region known to hold the object,
// such as live mode's tracked box grown by the furthest the object can have moved; the rays are
// clipped to it too. Error when no view's mask holds the object or no sample survives.
Result<HullResult> visualHull(const SceneDescription& scene, const std::vector<View>& views, std::uint32_t id,
                              const std::optional<constraints::Plane>& table,
                              const std::optional<constraints::Workspace>& workspace, const PipelineOptions& options,
                              const ViewRegions* regions = nullptr, const OrientedBox* within = nullptr);

// Grows *box along its own axes until, in every view, the ray of every vertex of the convex hull
// of the object's mask (undistorted, specks below silhouette_min_component_px ignored) meets it;
// a ray that misses adds its point nearest the box. Returns the largest growth of any side (m).
double coverSilhouettes(OrientedBox* box, const SceneDescription& scene, const std::vector<View>& views,
                        std::uint32_t id, const PipelineOptions& options, const ViewRegions* regions = nullptr);

}  // namespace tangent::perception
