#pragma once
// `tangent spheres`: sphere covers from link meshes, the report table and the picture.
#include <ostream>
#include <string>

#include "tangent/constraints/sphere_fitter.hpp"

namespace tangent::tools {

void printCoverTable(const std::vector<constraints::LinkCoverStats>& stats, double tolerance_m, std::ostream& out);

// The link meshes (grey) and the spheres (one colour per link, translucent in GLB) in the base
// frame at joint positions q, as ASCII PLY or binary glTF (.glb), chosen by the file name.
bool isViewFile(const std::string& path);
Diagnostics writeCoverView(const std::string& path, const constraints::RobotModel& model,
                           const constraints::SphereCover& cover, const Eigen::VectorXd& q);

}  // namespace tangent::tools
