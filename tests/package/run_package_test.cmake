# cmake -P script behind the ctest test package.install_and_plugin (tests/package/package.cmake).
# 1. cmake --install the build tree into WORK_DIR/prefix;
# 2. configure and build tests/package/plugin against it (find_package(fovea) via CMAKE_PREFIX_PATH),
#    with the main build's generator, compiler and flags;
# 3. run the installed `fovea run` on plugin/graph.json with the plugin over tests/data/images;
# 4. check the JSON lines: one packet from node "invert" per image.
cmake_minimum_required(VERSION 3.22)

foreach(var FOVEA_SOURCE_DIR FOVEA_BUILD_DIR WORK_DIR GENERATOR CXX_COMPILER MODULE_SUFFIX)
  if(NOT DEFINED ${var})
    message(FATAL_ERROR "run_package_test.cmake: -D${var}=... is required")
  endif()
endforeach()

set(prefix ${WORK_DIR}/prefix)
set(plugin_src ${FOVEA_SOURCE_DIR}/tests/package/plugin)
set(plugin_build ${WORK_DIR}/plugin-build)
set(out ${WORK_DIR}/out)
set(images ${FOVEA_SOURCE_DIR}/tests/data/images)
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR} ${out})

# run(STEP cmd...): runs a command, fails the test with its output when it does not exit 0.
function(run step)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
  if(NOT rc EQUAL 0)
    string(JOIN " " cmd ${ARGN})
    message(FATAL_ERROR "${step} failed (${rc}):\n  ${cmd}\n--- stdout\n${stdout}\n--- stderr\n${stderr}")
  endif()
  message(STATUS "${step}: ok")
  set(last_stdout "${stdout}" PARENT_SCOPE)
endfunction()

run("install" ${CMAKE_COMMAND} --install ${FOVEA_BUILD_DIR} --prefix ${prefix})
foreach(f bin/fovea include/fovea/engine/registry.hpp include/fovea/operators/register.hpp)
  if(NOT EXISTS ${prefix}/${f})
    message(FATAL_ERROR "install: ${prefix}/${f} is missing")
  endif()
endforeach()

set(configure_args -S ${plugin_src} -B ${plugin_build} -G ${GENERATOR}
  -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF)
if(MAKE_PROGRAM)
  list(APPEND configure_args -DCMAKE_MAKE_PROGRAM=${MAKE_PROGRAM})
endif()
if(BUILD_TYPE)
  list(APPEND configure_args -DCMAKE_BUILD_TYPE=${BUILD_TYPE})
endif()
if(CXX_FLAGS)
  list(APPEND configure_args "-DCMAKE_CXX_FLAGS=${CXX_FLAGS}")
endif()
run("configure plugin" ${CMAKE_COMMAND} ${configure_args})

# The plugin must have found the installed package, not the build tree or another install.
file(STRINGS ${plugin_build}/CMakeCache.txt fovea_dir REGEX "^fovea_DIR:")
string(REGEX REPLACE "^fovea_DIR:[A-Z]+=" "" fovea_dir "${fovea_dir}")
file(REAL_PATH ${prefix} real_prefix)
if(fovea_dir STREQUAL "" OR NOT EXISTS ${fovea_dir})
  message(FATAL_ERROR "configure plugin: fovea_DIR not set in ${plugin_build}/CMakeCache.txt")
endif()
file(REAL_PATH ${fovea_dir} real_fovea_dir)
string(FIND "${real_fovea_dir}" "${real_prefix}/" at)
if(NOT at EQUAL 0)
  message(FATAL_ERROR "configure plugin: found fovea in ${fovea_dir}, not in the test prefix ${prefix}")
endif()

run("build plugin" ${CMAKE_COMMAND} --build ${plugin_build})
set(plugin ${plugin_build}/fovea_example_plugin${MODULE_SUFFIX})
if(NOT EXISTS ${plugin})
  message(FATAL_ERROR "build plugin: ${plugin} was not built")
endif()

if(NOT IS_DIRECTORY ${images})
  message(FATAL_ERROR "test images missing: ${images}")
endif()
# --plugin is an option of `fovea` itself (every subcommand sees the plugin's node types).
run("fovea run" ${prefix}/bin/fovea --plugin ${plugin} run ${plugin_src}/graph.json --deterministic
  --arg images=${images} --arg out=${out})

# One packet line from node "invert", port "image", per image io.image_folder reads.
file(GLOB files ${images}/*)
set(expected 0)
foreach(f IN LISTS files)
  get_filename_component(ext ${f} LAST_EXT)
  string(TOLOWER "${ext}" ext)
  if(ext MATCHES "^\\.(png|jpg|jpeg|bmp|ppm)$")
    math(EXPR expected "${expected} + 1")
  endif()
endforeach()
set(jsonl ${out}/out.jsonl)
if(NOT EXISTS ${jsonl})
  message(FATAL_ERROR "fovea run: ${jsonl} was not written\n${last_stdout}")
endif()
file(STRINGS ${jsonl} lines)
set(inverted 0)
foreach(line IN LISTS lines)
  if(line MATCHES "\"node\": *\"invert\"" AND line MATCHES "\"port\": *\"image\"")
    math(EXPR inverted "${inverted} + 1")
  endif()
endforeach()
if(NOT inverted EQUAL expected OR expected EQUAL 0)
  list(LENGTH lines total)
  message(FATAL_ERROR "${jsonl}: ${inverted} packets from node \"invert\" (of ${total} lines), "
                      "expected one per image: ${expected}")
endif()
message(STATUS "package test passed: ${inverted} frames inverted by the plugin")
