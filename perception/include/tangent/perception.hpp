#pragma once
// tangent::perception, everything: scene descriptions (scene.yaml, BOP), depth/mask/colour images,
// minimum-volume oriented boxes, the scene pipeline and its report. Builds on tangent::constraints
// (the constraint-set model) and tangent::calib (the camera model).
#include "tangent/perception/bop.hpp"
#include "tangent/perception/images.hpp"
#include "tangent/perception/oriented_box.hpp"
#include "tangent/perception/pipeline.hpp"
#include "tangent/perception/report.hpp"
#include "tangent/perception/scene_description.hpp"
