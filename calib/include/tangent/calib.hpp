#pragma once
// Umbrella header of tangent::calib.
#include "tangent/calib/camera_io.hpp"
#include "tangent/calib/camera_model.hpp"
