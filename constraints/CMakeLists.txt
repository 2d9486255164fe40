# tangent::constraints — constraint sets, sphere covers, robot configs (later: the robot model
# and the ATACOM runtime). Must never link OpenCV or PCL: it goes into 1 kHz robot processes.
tangent_add_library(constraints
  SOURCES
    src/diagnostic.cpp
    src/yaml_reader.cpp
    src/yaml_writer.cpp
    src/constraint_set.cpp
    src/sphere_cover.cpp
    src/robot_config.cpp
    src/robot_model.cpp
    src/kinematics.cpp
    src/mesh.cpp
    src/sphere_fitter.cpp
    src/atacom.cpp
    src/rows.cpp
    src/atacom_filter.cpp
    src/filter_config.cpp
    src/cartesian_policy.cpp
    src/policy_runner.cpp
    src/srdf.cpp
  PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE urdfdom::urdfdom_model assimp::assimp Threads::Threads)
