#pragma once
// Robot poses recorded with the calibration images (format: tangent/poses):
//   format: tangent/poses
//   version: 1
//   poses:
//     - image: 000.png                       # file name inside the image folder
//       T_base_gripper: [[...], [...], [...], [0, 0, 0, 1]]   # gripper (flange/TCP) -> base, m
// Readers never throw; errors carry the line, column and key (poses[3].T_base_gripper).

#include <Eigen/Geometry>

#include <string>
#include <vector>

#include "tangent/core/diagnostic.hpp"

namespace tangent::calib {

struct RobotPose {
  std::string image;
  Eigen::Isometry3d T_base_gripper = Eigen::Isometry3d::Identity();
  int line = 0;  // 1-based line of the entry in its file, for pairing errors
  int column = 0;
};

Result<std::vector<RobotPose>> parsePoses(const std::string& text, const std::string& filename);
Result<std::vector<RobotPose>> readPoses(const std::string& path);
std::string writePoses(const std::vector<RobotPose>& poses);

}  // namespace tangent::calib
