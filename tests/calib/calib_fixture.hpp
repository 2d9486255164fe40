#pragma once
// Shared ground truth of the calib tests: one camera and the two boards.
#include "tangent/calib/board.hpp"
#include "tangent/calib/camera_model.hpp"

namespace tangent::calib::testing {

// a 640x480 camera with a noticeable barrel distortion
inline CameraModel trueCamera() {
  CameraModel c;
  c.name = "synthetic";
  c.width = 640;
  c.height = 480;
  c.K << 602.0, 0, 322.5, 0, 598.5, 238.25, 0, 0, 1;
  c.distortion_model = DistortionModel::kPlumbBob;
  c.distortion = {-0.12, 0.08, 0.0008, -0.0005, 0.0};
  return c;
}

// a 848x800 fisheye of about 160 degrees (the parameters of a typical tracking camera)
inline CameraModel fisheyeCamera() {
  CameraModel c;
  c.name = "fisheye";
  c.width = 848;
  c.height = 800;
  c.K << 286.2, 0, 421.6, 0, 286.4, 399.3, 0, 0, 1;
  c.distortion_model = DistortionModel::kFisheye;
  c.distortion = {-0.0081, 0.0452, -0.0418, 0.0079, 0.0};
  return c;
}

inline BoardSpec charuco() {
  BoardSpec b;
  b.type = BoardType::kCharuco;
  b.squares_x = 9;
  b.squares_y = 7;
  b.square_size_m = 0.03;
  b.marker_size_m = 0.022;
  b.dictionary = "DICT_5X5_100";
  return b;
}

// 8 x 5 inner corners: odd + even, so its pose is unambiguous
inline BoardSpec chessboard() {
  BoardSpec b;
  b.type = BoardType::kChessboard;
  b.squares_x = 9;
  b.squares_y = 6;
  b.square_size_m = 0.03;
  return b;
}

}  // namespace tangent::calib::testing
