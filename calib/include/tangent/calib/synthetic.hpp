#pragma once
// A synthetic camera for calibration boards: the ground truth that the calibration tests and
// `tangent calib synth` are scored against.
//
// Every pixel is the area average of the board texture over the pixel's footprint on the board
// plane: pixel corners are traced as rays through the lens (distortion inverted exactly) and
// intersected with the plane, and pixels whose footprint crosses an edge are supersampled by
// interpolating the footprint inside the pixel. Corners are therefore sub-pixel true, which is
// what makes a 0.5 % focal-length test meaningful. Blur, sensor noise and uneven lighting are
// applied afterwards.

#include <Eigen/Geometry>

#include <optional>
#include <random>
#include <vector>

#include "tangent/calib/board.hpp"
#include "tangent/calib/camera_model.hpp"
#include "tangent/calib/image.hpp"

namespace tangent::calib {

struct SyntheticOptions {
  double black = 25;               // grey level of black print under unit light
  double white = 225;              // grey level of white print
  double background = 110;         // grey level where no board is seen
  double light_gradient = 0;       // light varies by +-light_gradient/2 (fraction) across the image
  double light_angle_rad = 0;      // direction of that variation in the image
  double blur_sigma_px = 0;        // Gaussian defocus
  double noise_sigma = 0;          // additive Gaussian sensor noise (grey levels)
  int supersample = 8;             // samples per side on pixels that see an edge
  unsigned seed = 1;               // noise seed
};

Image8 renderBoardView(const BoardTexture& board, const CameraModel& camera, const Eigen::Isometry3d& T_camera_board,
                       const SyntheticOptions& options);

// True image positions of the board's inner corners (by id); nullopt behind the camera.
std::vector<std::optional<Eigen::Vector2d>> projectCorners(const BoardSpec& board, const CameraModel& camera,
                                                          const Eigen::Isometry3d& T_camera_board);

// Random board poses in front of the camera with the whole sheet inside the image (margin
// `margin_px`), tilted up to `max_tilt_rad`, at distances in [min_distance_m, max_distance_m].
std::vector<Eigen::Isometry3d> sampleBoardViews(const BoardSpec& board, const CameraModel& camera, int count,
                                                double min_distance_m, double max_distance_m, double max_tilt_rad,
                                                double margin_px, std::mt19937& rng);

// A hand-eye scene with known answers. Eye-in-hand: the camera rides on the gripper
// (T_gripper_camera) and the board lies fixed in the base frame (T_base_board). Eye-to-hand: the
// camera is fixed (T_base_camera) and the board is held by the gripper (T_gripper_board).
// The robot poses are derived from board views sampled as for intrinsics, so every image sees
// the whole board.
struct HandEyeScene {
  bool eye_in_hand = true;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();  // T_gripper_camera | T_base_camera
  Eigen::Isometry3d Y = Eigen::Isometry3d::Identity();  // T_base_board | T_gripper_board
  std::vector<Eigen::Isometry3d> T_base_gripper;        // exact robot poses
  std::vector<Eigen::Isometry3d> T_camera_board;        // exact board poses in the camera
};
HandEyeScene makeHandEyeScene(const BoardSpec& board, const CameraModel& camera, bool eye_in_hand, int count,
                              std::mt19937& rng);

// A pose perturbed by a random rotation of `rotation_sigma_rad` and translation of
// `translation_sigma_m` (per axis, Gaussian), e.g. robot encoder error.
Eigen::Isometry3d perturbPose(const Eigen::Isometry3d& T, double rotation_sigma_rad, double translation_sigma_m,
                              std::mt19937& rng);

}  // namespace tangent::calib

namespace tangent::calib {

// Fixed cameras on an arc around a work area, all looking at it, and board poses inside it
// (a board held up in front of them, facing them, tilted up to 25 degrees).
struct MultiCameraScene {
  std::vector<Eigen::Isometry3d> T_base_camera;  // per camera
  std::vector<Eigen::Isometry3d> T_base_board;   // per frame
};
MultiCameraScene makeMultiCameraScene(const BoardSpec& board, int cameras, int frames, std::mt19937& rng);

}  // namespace tangent::calib
