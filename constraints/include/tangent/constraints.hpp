#pragma once
// Umbrella header of tangent::constraints (no OpenCV, no PCL).
#include "tangent/constraints/constraint_set.hpp"
#include "tangent/constraints/diagnostic.hpp"
#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/robot_config.hpp"
#include "tangent/constraints/robot_model.hpp"
#include "tangent/constraints/sphere_cover.hpp"
