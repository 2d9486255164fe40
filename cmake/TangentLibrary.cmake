# tangent_add_library(NAME SOURCES ... [PUBLIC deps...] [PRIVATE deps...])
# One library per top-level folder: target tangent_NAME, alias and export name tangent::NAME,
# public headers in include/, our warnings kept private, installed into the exported package.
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
  install(TARGETS ${target} EXPORT tangentTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endfunction()
