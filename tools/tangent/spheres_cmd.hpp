#pragma once
// `tangent spheres`: sphere covers from link meshes, the report table and the picture.
#include <ostream>
#include <string>

#include "tangent/constraints/sphere_fitter.hpp"

namespace tangent::tools {

void printCoverTable(const std::vector<constraints::LinkCoverStats>& stats, double tolerance_m, std::ostream& out);

// ASCII PLY of the link meshes (grey) and the spheres (one colour per link) in the base frame at
// joint positions q; a file name ending in .glb is refused with the reason (PLY only).
Diagnostics writeCoverPly(const std::string& path, const constraints::RobotModel& model,
                          const constraints::SphereCover& cover, const Eigen::VectorXd& q);

}  // namespace tangent::tools
