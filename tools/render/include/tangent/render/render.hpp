#pragma once
// The synthetic renderer: a render spec (tangent/render YAML) describes a table, cameras, objects
// standing on the table and a depth-camera noise model; renderScene writes the scene folder of
// perception/README.md#scene-folder that perception reads, plus ground_truth.yaml (tangent/render-truth)
// for the accuracy tests. Deterministic: the same spec gives byte-identical files.

#include <Eigen/Geometry>

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "tangent/calib/camera_model.hpp"
#include "tangent/core/diagnostic.hpp"
#include "tangent/perception/scene_description.hpp"
#include "tangent/render/geometry.hpp"
#include "tangent/render/png.hpp"

namespace tangent::render {

inline constexpr const char* kRenderFormat = "tangent/render";
inline constexpr int kRenderVersion = 1;
inline constexpr const char* kTruthFormat = "tangent/render-truth";
inline constexpr int kTruthVersion = 1;

// A finite table slab whose top face is the plane z = height_m of the base frame.
struct Table {
  double height_m = 0.0;
  Eigen::Vector2d center_m = Eigen::Vector2d(0.5, 0.0);  // x, y of the top face's centre
  Eigen::Vector2d size_m = Eigen::Vector2d(1.0, 1.0);    // extent along base x, y
  double thickness_m = 0.04;
  std::array<std::uint8_t, 3> colour_rgb{150, 115, 80};
  double checker_m = 0.0;  // > 0: a checkerboard of this square size (RGB only), else plain

  TrueBox box() const;
};

// An optional infinite floor plane z = height_m (below the table), so that rays past the table
// edge measure something, as a real depth camera would.
struct Floor {
  bool enabled = false;
  double height_m = -0.75;
  std::array<std::uint8_t, 3> colour_rgb{90, 90, 95};
};

// What a depth camera does to the clean depth (applied after rendering, seeded per camera and
// frame). Depth noise is Gaussian along the ray with sigma(z) = sigma_a_m + sigma_b_per_m * z^2
// (structured-light / stereo error grows with distance squared). A pixel is near a depth edge
// when its (2 edge_width_px + 1)^2 window holds a clean depth differing by more than
// edge_threshold_m, or no depth at all; such a pixel is dropped with edge_dropout or else, with
// flying_probability, becomes a flying pixel: its depth moves a uniform fraction of the way to the
// most different depth in the window, along its own ray (a point floating between foreground and
// background; against nothing there is nothing to fly to). Every pixel also drops out with
// `dropout`. Depths outside [min_depth_m, max_depth_m] read 0 (no measurement). Extrinsic error:
// every camera's T_base_camera in scene.yaml is the true pose composed with a rotation of exactly
// extrinsic_rotation_rad about a random axis through the camera centre and a translation of exactly
// extrinsic_translation_m in a random direction; the images are rendered with the true pose.
struct NoiseModel {
  double sigma_a_m = 0.0;
  double sigma_b_per_m = 0.0;
  double dropout = 0.0;
  double edge_threshold_m = 0.02;
  int edge_width_px = 1;
  double flying_probability = 0.0;
  double edge_dropout = 0.0;
  double extrinsic_translation_m = 0.0;
  double extrinsic_rotation_rad = 0.0;
  double min_depth_m = 0.1;
  double max_depth_m = 10.0;

  double sigma(double depth_m) const { return sigma_a_m + sigma_b_per_m * depth_m * depth_m; }
};

struct RenderCamera {
  calib::CameraModel model;  // name, size, K, distortion, the TRUE T_base_camera
  double depth_scale_m = 0.001;
  Eigen::Isometry3d T_base_camera_written = Eigen::Isometry3d::Identity();  // what scene.yaml says
};

// Where an object is at a time t (seconds since frame 0) and how fast it goes there, base frame.
struct ObjectState {
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();            // of the object's origin
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();  // about the object's origin
};

struct Keyframe {
  double t_s = 0.0;
  Eigen::Isometry3d T_base_object = Eigen::Isometry3d::Identity();
};

// How an object moves (objects[].motion of the spec), one of:
//   constant velocity (keyframes empty): from the object's pose at t = 0, the origin moves by
//     velocity_mps t and the rotation turns by exp([angular_velocity_radps] t) on the left (a
//     base-frame angular velocity about the object's own origin);
//   keyframes (first at t = 0, strictly increasing): between keyframes i and i + 1 the origin
//     moves linearly and the rotation slerps (the shorter way), so both velocities are constant
//     on [t_i, t_i+1) in the base frame; after the last keyframe the object rests there. At a
//     keyframe's time the pose is exactly the keyframe's and the velocities are those of the
//     segment it starts.
struct ObjectMotion {
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();
  std::vector<Keyframe> keyframes;

  // T_base_object_start: the object's pose at t = 0 (the first keyframe's, with keyframes);
  // t = 0 gives exactly that pose, so frame 0 renders as the static scene would
  ObjectState stateAt(const Eigen::Isometry3d& T_base_object_start, double t_s) const;
};

struct RenderSpec {
  std::string file;  // the spec's path (mesh paths are relative to its folder)
  Table table;
  Floor floor;
  std::vector<RenderCamera> cameras;
  std::vector<RenderObject> objects;
  NoiseModel noise;
  std::uint64_t seed = 0;
  std::vector<std::string> frames{"000000"};
  // frames per second: the scene gets a timestamps file (frame k at k / frame_rate_hz, every
  // camera at once); 0: no timestamps
  double frame_rate_hz = 0.0;
  Eigen::Vector3d light_direction_base = Eigen::Vector3d(0.3, 0.2, 1.0).normalized();  // towards the light
  // by object id; objects without an entry stand still. Any entry makes the scene a moving one
  // (needs frame_rate_hz > 0): every frame is rendered at its own time and ground_truth.yaml gets
  // the per-frame states.
  std::map<long long, ObjectMotion> motions;

  bool moving() const { return !motions.empty(); }
  // frame f (index into frames) is at t = f / frame_rate_hz (0 without a frame rate)
  double frameTime(std::size_t frame_index) const;
  // every object's state at t (objects order); static objects keep their pose with zero velocity
  std::vector<ObjectState> statesAt(double t_s) const;
  // the objects placed at t (objects order), ready to ray-cast
  std::vector<RenderObject> objectsAt(double t_s) const;
};

// Errors are FILE:LINE:COLUMN: key.path: what is wrong (every problem found, in one pass).
Result<RenderSpec> parseRenderSpec(const std::string& text, const std::string& filename);
Result<RenderSpec> readRenderSpec(const std::string& path);

// One camera's noise-free render with the true pose.
struct CleanView {
  int width = 0;
  int height = 0;
  // along the optical axis, before the noise model: the surface the camera measures (through
  // transparent objects, none on dark ones, far behind on specular pixels: MaterialModel);
  // 0 where the ray hits nothing or nothing returns
  std::vector<double> depth_m;
  std::vector<std::uint16_t> ids;        // the nearest object's id (any material); 0 for table, floor and nothing
  std::vector<std::uint8_t> rgb;         // shaded colour, 3 bytes per pixel
  std::map<long long, long long> visible_pixels;  // per object id (every object has an entry)
};
// One camera's noise-free render of frame `frame_index` (objects placed at its time).
CleanView renderClean(const RenderSpec& spec, std::size_t camera_index, std::size_t frame_index = 0);

// Renders a spec's cameras frame after frame, as a simulator's loop does (tangent eval): each
// camera's rays and their table and floor hits are cast once, then render() draws the spec's
// objects where they are now. The same pixels as renderClean (render_test checks). A camera whose
// pose or intrinsics differ from the ones it was built with is cast again, so it is never wrong.
class FrameRenderer {
 public:
  explicit FrameRenderer(const RenderSpec& spec);
  CleanView render(const RenderSpec& spec, std::size_t camera_index) const;

 private:
  struct Impl;
  std::shared_ptr<const Impl> impl_;
};

// The noisy depth of one frame, in metres (0 = no measurement), deterministic for the seed.
std::vector<double> applyNoise(const CleanView& clean, const NoiseModel& noise, std::uint64_t seed);
// metres -> uint16 PNG units (round to nearest; 0 stays 0, beyond 65535 units reads 0)
std::vector<std::uint16_t> quantizeDepth(const std::vector<double>& depth_m, double depth_scale_m);
// the seed of camera `camera_index` at frame `frame_index` (distinct streams, stable)
std::uint64_t noiseSeed(std::uint64_t spec_seed, std::size_t camera_index, std::size_t frame_index);
// the seed of a camera's material effects (rim returns, dark returns, specular pixels): fixed per
// camera and pixel, the same in every frame (of a moving scene too), distinct from every noise stream
std::uint64_t materialSeed(std::uint64_t spec_seed, std::size_t camera_index);
// the written (perturbed) extrinsic of a camera: true pose * error, drawn from the seed
Eigen::Isometry3d perturbExtrinsic(const Eigen::Isometry3d& T_base_camera_true, const NoiseModel& noise,
                                   std::uint64_t seed);

// what scene.yaml says: written extrinsics, inline K/distortion, frames, object roles and margins
perception::SceneDescription sceneDescription(const RenderSpec& spec);

// Ground truth of a rendered scene (ground_truth.yaml).
struct TruthCamera {
  std::string name;
  Eigen::Isometry3d T_base_camera = Eigen::Isometry3d::Identity();          // true
  Eigen::Isometry3d T_base_camera_written = Eigen::Isometry3d::Identity();  // as in scene.yaml
  std::map<long long, long long> visible_pixels;                            // per object id
};
// one object in one frame of a moving scene
struct TruthObjectState {
  long long id = 0;
  ObjectState state;  // true pose and velocities at the frame's time
  TrueBox box;        // the true oriented box at that pose
  std::map<std::string, long long> visible_pixels;  // per camera name
};
struct TruthFrame {
  std::string name;
  double t_s = 0.0;
  std::vector<TruthObjectState> objects;  // every object, in the order of GroundTruth::objects
  const TruthObjectState* findObject(long long id) const;
};
// per frame and camera, the mask pixels of each object id
using FrameVisiblePixels = std::vector<std::vector<std::map<long long, long long>>>;  // [frame][camera]

struct GroundTruth {
  std::string file;
  Table table;
  std::vector<TruthCamera> cameras;
  std::vector<RenderObject> objects;  // shapes and true poses (meshes loaded); frame 0 of a moving scene
  // moving scenes: every frame, frame 0 included; empty for static scenes (every frame is frame 0)
  std::vector<TruthFrame> frames;
  const RenderObject* findObject(long long id) const;
  const TruthCamera* findCamera(const std::string& name) const;
};
// `visible` ([frame][camera]) is used for moving specs only: their per-frame list
std::string writeGroundTruth(const RenderSpec& spec, const std::vector<CleanView>& views,
                             const std::map<long long, std::string>& mesh_files,
                             const FrameVisiblePixels& visible = {});
Result<GroundTruth> parseGroundTruth(const std::string& text, const std::string& filename);
// `path` is ground_truth.yaml or the rendered folder holding it
Result<GroundTruth> readGroundTruth(const std::string& path);

enum class MaskLayout {
  kPalette,  // <camera>/masks/<frame>.png, 8-bit palette PNG, pixel = object id (ids <= 255)
  kBinary,   // <camera>/masks/<frame>/<id>.png, one 0/255 PNG per object
  kSam2,     // <camera>/masks/<id:03d>/<frame>.png, SAM2's per-object folders, 0/255
};
const char* toString(MaskLayout layout);

struct RenderProgress {
  std::size_t camera_index = 0;
  std::size_t camera_count = 0;
  std::string camera;
  long long object_pixels = 0;
  double seconds = 0;  // wall time of this camera (shown to the user, never tested)
};

struct RenderSummary {
  std::vector<CleanView> views;  // clean renders of frame 0, one per camera
  FrameVisiblePixels frame_visible_pixels;  // [frame][camera]: per object id, every frame
  std::vector<std::string> files;  // written, relative to the output folder
};

// Render every camera and write the scene folder into `out_dir`, which must not exist or be
// empty (with replace: an existing folder is replaced only after the new one is complete).
// Everything is first written to a sibling temporary folder and renamed at the end, so a failure
// leaves no partial output.
Result<RenderSummary> renderScene(const RenderSpec& spec, const std::string& out_dir, MaskLayout layout,
                                  bool replace, const std::function<void(const RenderProgress&)>& progress = {});

}  // namespace tangent::render
