#pragma once
// Hand-eye calibration from robot poses and board poses seen by the camera.
//
// Eye-in-hand: the camera rides on the gripper, the board lies still in the base frame;
//   T_base_board = T_base_gripper_i * X * T_camera_board_i for every view i, X = T_gripper_camera.
// Eye-to-hand: the camera stands still, the gripper holds the board;
//   T_gripper_board = inverse(T_base_gripper_i) * X * T_camera_board_i, X = T_base_camera.
// Methods: OpenCV's calibrateHandEye (AX = XB: Tsai-Lenz, Park-Martin, Horaud, Andreff,
// Daniilidis), with the second unknown averaged afterwards, and calibrateRobotWorldHandEye
// (AX = ZB, both unknowns at once: Shah, Li).

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::calib {

enum class HandEyeSetup { kEyeInHand, kEyeToHand };
enum class HandEyeMethod { kTsai, kPark, kHoraud, kAndreff, kDaniilidis, kShah, kLi };

const char* toString(HandEyeSetup setup);
const char* toString(HandEyeMethod method);
// "tsai", "park", ... ; false for an unknown name
bool parseHandEyeMethod(const std::string& name, HandEyeMethod* method);
std::vector<HandEyeMethod> allHandEyeMethods();

struct HandEyeResult {
  HandEyeMethod method = HandEyeMethod::kPark;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();  // T_gripper_camera | T_base_camera
  Eigen::Isometry3d Y = Eigen::Isometry3d::Identity();  // T_base_board | T_gripper_board
  // per view: how far the board pose predicted by that view is from Y
  std::vector<double> rotation_deg, translation_mm;
  double rms_rotation_deg = 0, max_rotation_deg = 0;
  double rms_translation_mm = 0, max_translation_mm = 0;
};

// Empty when the robot motion determines the hand-eye transform, else why not: hand-eye needs
// rotations between poses about at least two non-parallel axes (a pure translation, or turning
// about one axis only, leaves part of X unobservable).
std::string checkHandEyeMotion(const std::vector<Eigen::Isometry3d>& T_base_gripper, HandEyeSetup setup);

// Needs at least 3 views (paired T_base_gripper[i] and T_camera_board[i]). An error is a
// Diagnostic without a file (no file is involved) whose message is a sentence naming what is wrong.
Result<HandEyeResult> solveHandEye(HandEyeSetup setup, const std::vector<Eigen::Isometry3d>& T_base_gripper,
                                   const std::vector<Eigen::Isometry3d>& T_camera_board, HandEyeMethod method);

// rotation angle (degrees) and translation distance (mm) between two poses
double rotationDifferenceDeg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);
double translationDifferenceMm(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b);

// largest pairwise difference between the methods' X
struct MethodSpread {
  double rotation_deg = 0;
  double translation_mm = 0;
};
MethodSpread methodSpread(const std::vector<HandEyeResult>& results);

// The result file (format: tangent/handeye): setup, method, the transform under its frame name
// (T_gripper_camera or T_base_camera), the board pose (T_base_board or T_gripper_board) and the
// residuals.
struct HandEyeCalibration {
  HandEyeSetup setup = HandEyeSetup::kEyeInHand;
  HandEyeMethod method = HandEyeMethod::kPark;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d Y = Eigen::Isometry3d::Identity();
  int views = 0;
  double rms_rotation_deg = 0, rms_translation_mm = 0;
};
std::string writeHandEye(const HandEyeCalibration& calibration);
Result<HandEyeCalibration> parseHandEye(const std::string& text, const std::string& filename);
Result<HandEyeCalibration> readHandEye(const std::string& path);

}  // namespace tangent::calib
