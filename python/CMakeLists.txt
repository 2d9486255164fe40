# The Python module `tangent` (pybind11): python/README.md. Built into ${CMAKE_BINARY_DIR}/python, so
# that `PYTHONPATH=build/python python3 -c "import tangent"` works from the build tree, and installed
# into the system's dist-packages by `cmake --install`.

# The module is for the Python whose numpy and pybind11 come from Debian (python3-numpy,
# python3-pybind11): /usr/bin/python3, even when another python3 (pyenv, a venv) is first on PATH.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(WARNING "TANGENT_BUILD_PYTHON: Python 3 development files or pybind11 not found "
                  "(Debian: python3-dev pybind11-dev python3-pybind11); the Python module is not built")
  set(TANGENT_PYTHON_BUILT OFF PARENT_SCOPE)
  return()
endif()
set(TANGENT_PYTHON_BUILT ON PARENT_SCOPE)
set(TANGENT_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} PARENT_SCOPE)

# the bindings are split so that the two cores compile them side by side. NO_EXTRAS: no link-time
# optimisation in Release (pybind11's default), which linked the module serially for minutes in
# the benchmark build for a binding layer that only forwards to the libraries
pybind11_add_module(tangent_python MODULE NO_EXTRAS
  src/module.cpp src/robot.cpp src/constraint_set.cpp src/filter.cpp src/perception.cpp)
set_target_properties(tangent_python PROPERTIES
  OUTPUT_NAME _tangent
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python/tangent)
target_link_libraries(tangent_python PRIVATE tangent_cli tangent_warnings)

# the pure-Python part of the package, copied beside the extension
set(TANGENT_PYTHON_FILES tangent/__init__.py tangent/__init__.pyi tangent/py.typed)
foreach(f ${TANGENT_PYTHON_FILES})
  configure_file(${f} ${CMAKE_BINARY_DIR}/python/${f} COPYONLY)
endforeach()

# Where `cmake --install` puts the package: a folder on /usr/bin/python3's sys.path for the
# prefix (Debian: /usr/local/lib/python3.X/dist-packages for /usr/local, /usr/lib/python3/dist-packages
# for /usr); another prefix needs PYTHONPATH=<prefix>/<this>.
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_python_dir lib/python3/dist-packages)
else()
  set(_python_dir lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(TANGENT_PYTHON_INSTALL_DIR ${_python_dir} CACHE STRING "install folder of the Python package, relative to the prefix")
install(TARGETS tangent_python LIBRARY DESTINATION ${TANGENT_PYTHON_INSTALL_DIR}/tangent)
install(FILES ${TANGENT_PYTHON_FILES} DESTINATION ${TANGENT_PYTHON_INSTALL_DIR}/tangent)
