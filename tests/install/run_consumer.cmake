# Install the already-built tree into a scratch prefix, then configure, build and run two consumer
# projects against it:
#  - consumer/: find_package(tangent) with every component (constraints, calib, perception);
#  - robot_process/: find_package(tangent COMPONENTS constraints), configured with OpenCV, PNG,
#    PCL and assimp disabled (CMAKE_DISABLE_FIND_PACKAGE_*), so the package must not look them up
#    for a process that links only the filter.
file(REMOVE_RECURSE ${WORK_DIR})
execute_process(COMMAND ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${WORK_DIR}/prefix
  RESULT_VARIABLE rc)
if(rc)
  message(FATAL_ERROR "install failed (${rc})")
endif()
if(NOT EXISTS ${WORK_DIR}/prefix/bin/tangent)
  message(FATAL_ERROR "the tangent binary was not installed")
endif()
file(GLOB_RECURSE installed_detail ${WORK_DIR}/prefix/include/tangent/perception/detail/*)
if(installed_detail)
  message(FATAL_ERROR "perception's internal headers were installed: ${installed_detail}")
endif()

function(build_and_run name)
  cmake_parse_arguments(C "" "EXPECT" "CONFIGURE_ARGS;RUN_ARGS" ${ARGN})
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/install/${name} -B ${WORK_DIR}/${name}
    -DCMAKE_PREFIX_PATH=${WORK_DIR}/prefix ${C_CONFIGURE_ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "configuring ${name} failed (${rc}):\n${out}\n${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} --build ${WORK_DIR}/${name} RESULT_VARIABLE rc OUTPUT_VARIABLE out
    ERROR_VARIABLE err)
  if(rc)
    message(FATAL_ERROR "building ${name} failed (${rc}):\n${out}\n${err}")
  endif()
  execute_process(COMMAND ${WORK_DIR}/${name}/${name} ${C_RUN_ARGS} RESULT_VARIABLE rc OUTPUT_VARIABLE out
    ERROR_VARIABLE err)
  message(STATUS "${name}: ${out}")
  if(rc OR NOT out MATCHES "${C_EXPECT}")
    message(FATAL_ERROR "${name} did not run (${rc}): ${out}${err}")
  endif()
endfunction()

build_and_run(consumer EXPECT "boxes: 2" RUN_ARGS ${SOURCE_DIR}/data/samples/constraints.yaml)
build_and_run(robot_process EXPECT "steps: 2000"
  CONFIGURE_ARGS -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=TRUE -DCMAKE_DISABLE_FIND_PACKAGE_PNG=TRUE
                 -DCMAKE_DISABLE_FIND_PACKAGE_PCL=TRUE -DCMAKE_DISABLE_FIND_PACKAGE_assimp=TRUE
  RUN_ARGS ${SOURCE_DIR}/data/robots/fr3/fr3.yaml ${SOURCE_DIR}/data/samples/constraints.yaml
           ${SOURCE_DIR}/data/filters/pick_fr3.yaml)

# the Python module, when it was built: installed beside the libraries, importable from the
# prefix's dist-packages, and passing the bindings' tests from there (not from the build tree)
if(PYTHON_EXECUTABLE)
  set(site ${WORK_DIR}/prefix/${PYTHON_INSTALL_DIR})
  if(NOT EXISTS ${site}/tangent/__init__.py OR NOT EXISTS ${site}/tangent/__init__.pyi)
    message(FATAL_ERROR "the Python package was not installed into ${site}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env PYTHONPATH=${site} ${PYTHON_EXECUTABLE} -c
    "import tangent; assert tangent.__file__.startswith('${site}'), tangent.__file__; print('import tangent', tangent.__version__, 'from', tangent.__file__)"
    WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}")
  if(rc)
    message(FATAL_ERROR "the installed module does not import (${rc}): ${out}${err}")
  endif()
  execute_process(COMMAND ${CMAKE_COMMAND} -E env TANGENT_PYTHONPATH=${site} PYTHONDONTWRITEBYTECODE=1
    TANGENT_BIN=${WORK_DIR}/prefix/bin/tangent
    ${PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider test_bindings.py test_stubs.py
    WORKING_DIRECTORY ${SOURCE_DIR}/tests/python RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "installed module: ${out}")
  if(rc)
    message(FATAL_ERROR "the installed module fails its tests (${rc}): ${out}${err}")
  endif()
endif()
