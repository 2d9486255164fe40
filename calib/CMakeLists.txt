# tangent::calib — the camera model and its file formats (later: intrinsics, hand-eye and
# multi-camera calibration). Knows nothing of perception or constraints.
add_library(tangent_calib
  src/camera_model.cpp
  src/camera_io.cpp
)
add_library(tangent::calib ALIAS tangent_calib)
set_target_properties(tangent_calib PROPERTIES EXPORT_NAME calib OUTPUT_NAME tangent_calib)
target_include_directories(tangent_calib PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(tangent_calib
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp $<BUILD_INTERFACE:tangent_warnings>)
target_compile_features(tangent_calib PUBLIC cxx_std_17)
install(TARGETS tangent_calib EXPORT tangentTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
