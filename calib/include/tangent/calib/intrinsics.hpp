#pragma once
// Camera intrinsics from board views: OpenCV's calibrateCamera (Zhang's method + Levenberg-
// Marquardt over K, plumb-bob distortion and one board pose per view), or cv::fisheye::calibrate
// for wide-angle lenses (the Kannala-Brandt model, k1..k4).

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "tangent/calib/board.hpp"
#include "tangent/calib/camera_model.hpp"
#include "tangent/calib/detection.hpp"
#include "tangent/core/diagnostic.hpp"

namespace tangent::calib {

struct IntrinsicsOptions {
  // kPlumbBob: calibrateCamera; kFisheye: cv::fisheye::calibrate (kNone is refused)
  DistortionModel model = DistortionModel::kPlumbBob;
  int min_views = 5;       // fewer usable views is an error (needed vs found in the message)
  bool fix_k3 = false;     // plumb bob: estimate k1, k2, p1, p2 only; fisheye: k1, k2 only
  bool fix_tangential = false;  // plumb bob only
};

struct ViewResidual {
  std::string image;
  int corners = 0;
  double rms_px = 0;  // sqrt(mean squared 2D reprojection error), as OpenCV reports it
  Eigen::Isometry3d T_camera_board = Eigen::Isometry3d::Identity();
};

struct IntrinsicsResult {
  CameraModel camera;  // T_base_camera identity
  double rms_px = 0;   // over all corners of all views, OpenCV's definition
  std::vector<ViewResidual> views;
};

// `views` are the usable detections (ok == true), all of one width x height. An error names the
// image (BoardDetection::image) it is about, or else `source` (the image folder), at line 0.
Result<IntrinsicsResult> calibrateIntrinsics(const BoardSpec& board, const std::vector<BoardDetection>& views,
                                             const IntrinsicsOptions& options, const std::string& source);

// Where the board corners fell over the image area, one colour per view, over a faint grid, so
// gaps in coverage (usually the image corners, where distortion is strongest) are obvious.
Image8 coveragePicture(int width, int height, const std::vector<BoardDetection>& views);

// Board pose in the camera from one detection with known intrinsics (IPPE, then Levenberg-
// Marquardt on the pixel reprojection error through the camera's own model), and the RMS
// reprojection error of that pose. False when PnP fails.
bool boardPose(const BoardSpec& board, const CameraModel& camera, const BoardDetection& view,
               Eigen::Isometry3d* T_camera_board, double* rms_px);

}  // namespace tangent::calib
