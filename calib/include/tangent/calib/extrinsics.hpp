#pragma once
// Relative poses of several fixed cameras from simultaneous views of one board: board poses per
// camera from PnP, chained over the cameras that see the board together, then refined jointly
// (every camera pose and every board pose) by Levenberg-Marquardt on the reprojection error of
// all corners. Intrinsics stay fixed.

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "tangent/calib/board.hpp"
#include "tangent/calib/camera_model.hpp"
#include "tangent/calib/detection.hpp"
#include "tangent/core/diagnostic.hpp"

namespace tangent::calib {

struct CameraViews {
  std::string name;
  CameraModel camera;                     // intrinsics (its T_base_camera is ignored)
  std::vector<BoardDetection> detections;  // one per frame, frames in the same order for every camera
};

struct ExtrinsicsResult {
  std::vector<Eigen::Isometry3d> T_reference_camera;  // per camera; identity for the reference
  std::vector<double> rms_px;                         // per camera, after the joint refinement
  std::vector<int> frames_seen;                       // per camera, frames used
  int frames_used = 0;                                // frames seen by at least two cameras
};

// An error is a Diagnostic without a file (no file is involved): its message is a sentence saying
// which camera is not connected and how many shared frames it has.
Result<ExtrinsicsResult> calibrateExtrinsics(const BoardSpec& board, const std::vector<CameraViews>& cameras,
                                             int reference, int min_shared_frames = 3);

}  // namespace tangent::calib
