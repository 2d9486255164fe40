#pragma once
// tangent::constraints, everything a robot-side process links (no OpenCV, no PCL, no assimp): the
// formats (constraint sets, sphere covers, robot and filter configs), the robot model and its
// kinematics, SRDF self-collision pairs, the constraint rows, ATACOM, the filter, the policy
// runner and the Cartesian policy mapping. Mesh loading and sphere fitting are in
// tangent/robot_tools.hpp (target tangent::robot_tools).
#include "tangent/core.hpp"
#include "tangent/constraints/atacom.hpp"
#include "tangent/constraints/atacom_filter.hpp"
#include "tangent/constraints/cartesian_policy.hpp"
#include "tangent/constraints/constraint_set.hpp"
#include "tangent/constraints/filter_config.hpp"
#include "tangent/constraints/kinematics.hpp"
#include "tangent/constraints/policy_runner.hpp"
#include "tangent/constraints/robot_config.hpp"
#include "tangent/constraints/robot_model.hpp"
#include "tangent/constraints/rows.hpp"
#include "tangent/constraints/sphere_cover.hpp"
#include "tangent/constraints/srdf.hpp"
