# Three targets in this folder, from the fewest dependencies to the most:
#  - tangent::core (core/): errors, YAML reading/writing, the worker pool; shared by every library.
#  - tangent::constraints: what a 1 kHz robot process links — the formats (constraint sets, sphere
#    covers, robot and filter configs), the robot model from its URDF (urdfdom), SRDF self-collision
#    pairs (TinyXML), kinematics, the constraint rows, ATACOM, the filter and the policy runner.
#  - tangent::robot_tools: offline robot tools — link meshes (assimp) and sphere fitting.
# None of them links OpenCV or PCL.
add_subdirectory(core)

tangent_add_library(constraints
  SOURCES
    src/constraint_set.cpp
    src/sphere_cover.cpp
    src/robot_config.cpp
    src/robot_model.cpp
    src/kinematics.cpp
    src/atacom.cpp
    src/rows.cpp
    src/snapshot.cpp
    src/robot_link.cpp
    src/atacom_filter.cpp
    src/filter_config.cpp
    src/cartesian_policy.cpp
    src/policy_runner.cpp
    src/srdf.cpp
  PUBLIC tangent_core Eigen3::Eigen
  PRIVATE urdfdom::urdfdom_model TinyXML::TinyXML)

# Headers stay in include/tangent/constraints/ (mesh.hpp, sphere_fitter.hpp) so include paths do
# not change; a consumer that includes them links tangent::robot_tools.
tangent_add_library(robot_tools
  SOURCES src/mesh.cpp src/sphere_fitter.cpp
  PUBLIC tangent_constraints
  PRIVATE urdfdom::urdfdom_model assimp::assimp)
