#pragma once
// The constraint set: what perception hands to the filter (constraints/README.md#constraint-set).
// Pure data in the robot base frame; metres, radians, seconds.

#include <Eigen/Core>

#include <optional>
#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::constraints {

// Every robot sphere stays inside [min, max] (axis-aligned in the base frame).
struct Workspace {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
};

// Every robot sphere stays on the side normal . x >= offset_m (normal is unit length).
struct Plane {
  std::string name;
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset_m = 0.0;
};

// How perception made a box (constraints/README.md#constraint-set, `source`): from the object's
// depth points, from its points grown to cover its masks, or from the visual hull of its masks
// when its depth was missing or wrong (transparent, dark, specular).
enum class BoxSourceMethod { kPoints, kPointsAndSilhouette, kHull };
const char* toString(BoxSourceMethod method);  // "points", "points+silhouette", "hull"
// The inverse of toString; nullopt for any other text.
std::optional<BoxSourceMethod> parseBoxSourceMethod(const std::string& text);

struct BoxSource {
  BoxSourceMethod method = BoxSourceMethod::kPoints;
  std::vector<std::string> views;      // names of the cameras whose masks hold the object
  double valid_depth_share = 0.0;      // of the object's mask pixels: with a valid depth, in [0, 1]
  // of the mask pixels: the share whose depth became one of the object's points, i.e. survived
  // the edge and flying-pixel tests, no other view contradicted it, and it is off the table
  // (and in the nearest cluster, for an object one camera sees)
  double consistent_depth_share = 0.0;
  bool conservative = false;           // a hull from one view only: the cone down to the table
};

// Every robot sphere stays outside this oriented box.
struct Box {
  std::string name;
  long long id = -1;  // perception's object id; -1 when the box was not perceived
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_base_box = Eigen::Matrix3d::Identity();  // columns are the box axes
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();          // full edge lengths
  Eigen::Vector3d velocity_mps = Eigen::Vector3d::Zero();
  Eigen::Vector3d angular_velocity_radps = Eigen::Vector3d::Zero();
  long long points = 0;  // fused points the box was fitted to
  long long views = 0;   // cameras that saw the object
  std::optional<BoxSource> source;  // absent for boxes not made by perception
};

struct ConstraintSet {
  std::string frame = "base";
  std::string created;      // ISO 8601 UTC, optional on read
  std::string source_scene;  // source.scene
  std::string source_tool;   // source.tool
  double margin_m = 0.0;    // clearance added to every sphere for scene constraints
  std::optional<Workspace> workspace;
  std::vector<Plane> planes;
  std::vector<Box> boxes;
};

inline constexpr const char* kConstraintSetFormat = "tangent/constraints";
inline constexpr int kConstraintSetVersion = 1;

// Parse `text` (reported as `filename` in diagnostics). Never throws.
Result<ConstraintSet> parseConstraintSet(const std::string& text, const std::string& filename);
Result<ConstraintSet> readConstraintSet(const std::string& path);

// Stable YAML: fixed key order, shortest round-trip numbers.
std::string writeConstraintSet(const ConstraintSet& set);
// Writes atomically (temporary file + rename), so a failed run never leaves half a file.
Diagnostics saveConstraintSet(const ConstraintSet& set, const std::string& path);

}  // namespace tangent::constraints
