#pragma once
// tangent::robot_tools, the offline robot tools: link meshes (assimp) and sphere covers fitted to
// them. Builds on tangent/constraints.hpp.
#include "tangent/constraints.hpp"
#include "tangent/constraints/mesh.hpp"
#include "tangent/constraints/sphere_fitter.hpp"
