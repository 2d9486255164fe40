# tangent::perception — scene descriptions (later: depth/mask I/O, lifting, fusion, boxes).
# Uses constraints only for the constraint-set model and calib only for the camera model.
tangent_add_library(perception
  SOURCES src/scene_description.cpp
  PUBLIC tangent_constraints tangent_calib
  PRIVATE yaml-cpp)
