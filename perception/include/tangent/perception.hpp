#pragma once
// Umbrella header of tangent::perception.
#include "tangent/perception/scene_description.hpp"
