find_package(GTest REQUIRED)
include(GoogleTest)

# Harness, fake clock and the test-only node types (tests/support/).
file(GLOB FOVEA_SUPPORT_SOURCES CONFIGURE_DEPENDS support/*.cpp)
add_library(fovea_test_support STATIC ${FOVEA_SUPPORT_SOURCES})
target_link_libraries(fovea_test_support PUBLIC fovea_operators fovea_engine GTest::gtest opencv_imgproc opencv_imgcodecs)
fovea_warnings(fovea_test_support)

set(FOVEA_TEST_ENV
  "FOVEA_BIN=$<TARGET_FILE:fovea>"
  "FOVEA_SOURCE_DIR=${PROJECT_SOURCE_DIR}"
  "FOVEA_BUILD_DIR=${PROJECT_BINARY_DIR}")

# One precompiled header for every test executable (pch/test_pch.hpp says why). It is built
# once, by this otherwise empty target, and reused: the suites share its compile options.
option(FOVEA_TEST_PCH "Precompile the test executables' common headers" ON)
if(FOVEA_TEST_PCH)
  add_executable(fovea_test_pch pch/pch_owner.cpp)
  target_link_libraries(fovea_test_pch PRIVATE fovea_test_support)
  target_compile_definitions(fovea_test_pch PRIVATE
    FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOVEA_BUILD_DIR="${PROJECT_BINARY_DIR}")
  fovea_warnings(fovea_test_pch)
  target_precompile_headers(fovea_test_pch PRIVATE pch/test_pch.hpp)
endif()

function(fovea_test_suite name dir)
  file(GLOB srcs CONFIGURE_DEPENDS ${dir}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs})
  target_link_libraries(${name} PRIVATE fovea_test_support GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOVEA_BUILD_DIR="${PROJECT_BINARY_DIR}")
  fovea_warnings(${name})
  if(FOVEA_TEST_PCH)
    target_precompile_headers(${name} REUSE_FROM fovea_test_pch)
  endif()
  add_dependencies(${name} fovea)
  gtest_discover_tests(${name} DISCOVERY_MODE PRE_TEST PROPERTIES ENVIRONMENT "${FOVEA_TEST_ENV}" TIMEOUT 120)
endfunction()

fovea_test_suite(fovea_engine_tests engine)
fovea_test_suite(fovea_operator_tests operators)
fovea_test_suite(fovea_cli_tests cli)
if(TARGET fovea_cli_tests)
  # The table-1 scenario generator is the tool's own code (its layouts are tested directly).
  target_sources(fovea_cli_tests PRIVATE ${PROJECT_SOURCE_DIR}/tools/eval_recognition.cpp)
  target_link_libraries(fovea_cli_tests PRIVATE fovea_hw)
endif()
fovea_test_suite(fovea_control_tests control)
fovea_test_suite(fovea_hw_tests hw)
if(TARGET fovea_hw_tests)
  target_link_libraries(fovea_hw_tests PRIVATE fovea_hw opencv_calib3d)
endif()

fovea_test_suite(fovea_robot_tests robot)
fovea_test_suite(fovea_skill_tests skills)
if(TARGET fovea_skill_tests)
  target_link_libraries(fovea_skill_tests PRIVATE fovea_skills fovea_hw)
endif()
fovea_test_suite(fovea_sequencer_tests sequencer)
if(TARGET fovea_sequencer_tests)
  target_link_libraries(fovea_sequencer_tests PRIVATE fovea_sequencer)
endif()
fovea_test_suite(fovea_planner_tests planner)
if(TARGET fovea_planner_tests)
  target_link_libraries(fovea_planner_tests PRIVATE fovea_sequencer)
endif()

# Whole-program checks: CLI, golden cases, schema, packaging (each file owns its tests).
include(${CMAKE_CURRENT_SOURCE_DIR}/checks.cmake OPTIONAL)
include(${CMAKE_CURRENT_SOURCE_DIR}/package/package.cmake OPTIONAL)
if(FOVEA_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FOVEA_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()
