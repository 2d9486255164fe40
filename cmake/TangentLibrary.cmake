# tangent_add_library(NAME SOURCES ... [PUBLIC deps...] [PRIVATE deps...])
# One library target tangent_NAME, alias and export name tangent::NAME, public headers in the
# calling folder's include/, our warnings kept private. Each library has its own export set
# (tangent_NAME-targets.cmake), so the package config loads only the components a consumer asks
# for and looks up only their dependencies (cmake/tangentConfig.cmake.in).
function(tangent_add_library name)
  cmake_parse_arguments(L "" "" "SOURCES;PUBLIC;PRIVATE" ${ARGN})
  set(target tangent_${name})
  add_library(${target} ${L_SOURCES})
  add_library(tangent::${name} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME ${target})
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_link_libraries(${target} PUBLIC ${L_PUBLIC} PRIVATE ${L_PRIVATE} $<BUILD_INTERFACE:tangent_warnings>)
  target_compile_features(${target} PUBLIC cxx_std_17)
  install(TARGETS ${target} EXPORT ${target}-targets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(EXPORT ${target}-targets NAMESPACE tangent:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tangent)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/include)
    install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  endif()
endfunction()
