# tangent_view: the self-contained HTML pages of `tangent view` (tools/view/README.md): a scene, a
# robot's sphere cover, a filter replay, drawn with three.js in one file that needs no network.
#
# three.js comes from the npm registry (package `three`, pinned in package.json) and is fetched once at
# configure time into TANGENT_NPM_DIR (default: .cache/npm in the source tree, outside every
# build folder, so new build folders and offline machines reuse it); the build embeds it into the
# program, and every page inlines it. Point TANGENT_NPM_DIR at a folder holding
# node_modules (copied from a machine that fetched them) to build without the registry.

# the packages and their versions: tools/view/package.json
file(READ ${CMAKE_CURRENT_SOURCE_DIR}/package.json npm_package)
string(JSON TANGENT_THREE_VERSION GET "${npm_package}" dependencies three)
set(TANGENT_NPM_DIR ${PROJECT_SOURCE_DIR}/.cache/npm CACHE PATH "npm prefix holding node_modules/three (and the browser tests' packages)")
set(three ${TANGENT_NPM_DIR}/node_modules/three)
set(three_files ${three}/build/three.module.min.js ${three}/examples/jsm/controls/OrbitControls.js)

# fetched when a package is missing or at another version than package.json pins
set(need_fetch OFF)
foreach(section dependencies devDependencies)
  string(JSON count LENGTH "${npm_package}" ${section})
  math(EXPR last "${count} - 1")
  foreach(i RANGE ${last})
    string(JSON name MEMBER "${npm_package}" ${section} ${i})
    string(JSON version GET "${npm_package}" ${section} ${name})
    set(installed "")
    if(EXISTS ${TANGENT_NPM_DIR}/node_modules/${name}/package.json)
      file(READ ${TANGENT_NPM_DIR}/node_modules/${name}/package.json installed_package)
      string(JSON installed GET "${installed_package}" version)
    endif()
    if(NOT installed STREQUAL version)
      set(need_fetch ON)
    endif()
  endforeach()
endforeach()
if(need_fetch)
  find_program(TANGENT_NPM npm)
  if(NOT TANGENT_NPM)
    message(FATAL_ERROR "tangent view needs three.js ${TANGENT_THREE_VERSION} from npm: install npm "
                        "(Debian: apt-get install npm) or set TANGENT_NPM_DIR to a folder with its node_modules")
  endif()
  message(STATUS "fetching the npm packages of tools/view/package.json (three ${TANGENT_THREE_VERSION}) into ${TANGENT_NPM_DIR}")
  file(MAKE_DIRECTORY ${TANGENT_NPM_DIR})
  configure_file(${CMAKE_CURRENT_SOURCE_DIR}/package.json ${TANGENT_NPM_DIR}/package.json COPYONLY)
  execute_process(COMMAND ${TANGENT_NPM} install --no-audit --no-fund --no-package-lock
                  WORKING_DIRECTORY ${TANGENT_NPM_DIR} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  foreach(f ${three_files})
    if(rc OR NOT EXISTS ${f})
      message(FATAL_ERROR "npm install in ${TANGENT_NPM_DIR} failed (${rc}): ${out}${err}")
    endif()
  endforeach()
endif()

# the page's parts as C++ string constants (view_assets.cpp), regenerated when one changes
set(assets ${three_files} ${CMAKE_CURRENT_SOURCE_DIR}/viewer.js ${CMAKE_CURRENT_SOURCE_DIR}/page.html
  ${three}/LICENSE)
# lists travel to the script with | between items (a ; would split the command's arguments)
string(REPLACE ";" "|" assets_arg "${assets}")
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp
          -DASSETS=${assets_arg} -DNAMES=kThreeJs|kOrbitControlsJs|kViewerJs|kPageHtml|kThreeLicense
          -DTHREE_VERSION=${TANGENT_THREE_VERSION} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  DEPENDS ${assets} ${CMAKE_CURRENT_SOURCE_DIR}/embed.cmake
  COMMENT "Embedding three.js ${TANGENT_THREE_VERSION} and the viewer" VERBATIM)

add_library(tangent_view STATIC view.cpp ${CMAKE_CURRENT_BINARY_DIR}/view_assets.cpp)
target_include_directories(tangent_view PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tangent_view PUBLIC tangent_perception tangent_constraints tangent_robot_tools
  PRIVATE tangent_warnings)
