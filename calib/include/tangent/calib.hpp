#pragma once
// tangent::calib, everything: the camera model and its files, calibration boards, the synthetic
// board camera, intrinsics, hand-eye and multi-camera extrinsics.
#include "tangent/calib/board.hpp"
#include "tangent/calib/camera_io.hpp"
#include "tangent/calib/camera_model.hpp"
#include "tangent/calib/detection.hpp"
#include "tangent/calib/extrinsics.hpp"
#include "tangent/calib/handeye.hpp"
#include "tangent/calib/image.hpp"
#include "tangent/calib/intrinsics.hpp"
#include "tangent/calib/pose_math.hpp"
#include "tangent/calib/poses.hpp"
#include "tangent/calib/synthetic.hpp"
