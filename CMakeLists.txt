cmake_minimum_required(VERSION 3.22)
project(fovea VERSION 0.1.0 LANGUAGES CXX)

# Options default on only when Fovea is the top-level project (fmt/Taskflow habit).
set(FOVEA_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(FOVEA_TOP_LEVEL ON)
endif()
option(FOVEA_BUILD_TESTS "Build the test suite" ${FOVEA_TOP_LEVEL})
option(FOVEA_BUILD_BENCH "Build the benchmarks" ${FOVEA_TOP_LEVEL})
option(FOVEA_BUILD_FUZZ "Build libFuzzer targets (clang only)" OFF)
option(FOVEA_WARNINGS_AS_ERRORS "Treat warnings as errors" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

include(GNUInstallDirs)
# Shared engine: the CLI and out-of-tree operator plugins must see one registry and one runtime.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
include(cmake/FoveaWarnings.cmake)

find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(TBB REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(spdlog REQUIRED)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)

# ---- fovea_engine: packets, node contract, registry, graph files, runtime ----
file(GLOB FOVEA_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.cpp)
add_library(fovea_engine SHARED ${FOVEA_ENGINE_SOURCES})
add_library(fovea::engine ALIAS fovea_engine)
target_include_directories(fovea_engine PUBLIC
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/fovea>)
target_link_libraries(fovea_engine PUBLIC opencv_core nlohmann_json::nlohmann_json TBB::tbb
  PRIVATE spdlog::spdlog Threads::Threads ${CMAKE_DL_LIBS})
target_include_directories(fovea_engine SYSTEM PUBLIC $<BUILD_INTERFACE:${OpenCV_INCLUDE_DIRS}>)
target_compile_features(fovea_engine PUBLIC cxx_std_20)  # consumers (plugins) need C++20 too
target_compile_definitions(fovea_engine PUBLIC FOVEA_VERSION="${PROJECT_VERSION}")
fovea_warnings(fovea_engine)

# ---- fovea_robot: the robot description (DESIGN §13) and its strict JSON reader, shared by the
# simulator (hw/) and the vision operators that need the camera geometry (realsize, pos3d, gaze).
# A layer between engine and {operators, hw}: the engine stays free of Eigen and camera models.
file(GLOB FOVEA_ROBOT_SOURCES CONFIGURE_DEPENDS robot/*.cpp)
add_library(fovea_robot SHARED ${FOVEA_ROBOT_SOURCES})
add_library(fovea::robot ALIAS fovea_robot)
target_link_libraries(fovea_robot PUBLIC fovea_engine Eigen3::Eigen opencv_core PRIVATE opencv_calib3d spdlog::spdlog)
fovea_warnings(fovea_robot)

# ---- fovea_operators: vision operators, one file pair each ----
file(GLOB_RECURSE FOVEA_OPERATOR_SOURCES CONFIGURE_DEPENDS operators/*.cpp)
add_library(fovea_operators SHARED ${FOVEA_OPERATOR_SOURCES})
add_library(fovea::operators ALIAS fovea_operators)
target_link_libraries(fovea_operators PUBLIC fovea_robot fovea_engine
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_videoio spdlog::spdlog)
fovea_warnings(fovea_operators)

# The contour tracker's inner loops (Hausdorff search, ROI Canny) and the colour threshold's vector
# loop and blob moments (the recognition smoke run renders and segments 400 frames) are optimised in every build type,
# like the renderer below: `fovea eval-track` and the ASan tests run them over hundreds of frames.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(operators/track/hausdorff.cpp operators/edge/canny.cpp operators/color/threshold.cpp
    operators/blob/extract.cpp operators/blob/hull.cpp operators/blob/run_components.cpp PROPERTIES COMPILE_OPTIONS "-O2")
endif()
# color.threshold's wider kernels (operators/color/threshold_kernel.hpp), chosen at run time; on
# other processors they compile to stubs and the baseline kernel runs.
if(CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64" AND CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(operators/color/threshold_avx2.cpp PROPERTIES COMPILE_OPTIONS "-O2;-mavx2")
  set_source_files_properties(operators/color/threshold_avx512.cpp PROPERTIES COMPILE_OPTIONS
    "-O2;-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-mavx512cd")
  set_source_files_properties(operators/color/threshold_avx512_vbmi.cpp PROPERTIES COMPILE_OPTIONS
    "-O2;-mavx512f;-mavx512bw;-mavx512vl;-mavx512dq;-mavx512cd;-mavx512vbmi")
endif()

# ---- fovea_hw: device interfaces and back-ends, the simulated world and camera (hw/sim/) ----
file(GLOB_RECURSE FOVEA_HW_SOURCES CONFIGURE_DEPENDS hw/*.cpp)
add_library(fovea_hw SHARED ${FOVEA_HW_SOURCES})
add_library(fovea::hw ALIAS fovea_hw)
# espeak-ng (hw.speech) ships a pkg-config file, no CMake package.
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
target_link_libraries(fovea_hw PUBLIC fovea_robot fovea_engine Eigen3::Eigen
  PRIVATE opencv_imgproc opencv_calib3d PkgConfig::ESPEAK_NG)
fovea_warnings(fovea_hw)
# The per-pixel renderer, the ray intersections and motion control's grid search and arcs are
# optimised in every build type: unoptimised Eigen makes a Debug or ASan frame take seconds, and
# the hw tests render hundreds of frames and plan thousands of arcs.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(hw/sim/renderer.cpp hw/sim/scene.cpp hw/sim/ground_truth.cpp hw/motion/nav_grid.cpp
    hw/motion/trajectory.cpp PROPERTIES COMPILE_OPTIONS "-O2")
endif()

# ---- fovea_skills: skill runtime (declarations in skills/<server>/*.json, behaviours in graphs/) ----
file(GLOB_RECURSE FOVEA_SKILL_SOURCES CONFIGURE_DEPENDS skills/*.cpp)
if(FOVEA_SKILL_SOURCES)
  add_library(fovea_skills SHARED ${FOVEA_SKILL_SOURCES})
  add_library(fovea::skills ALIAS fovea_skills)
  target_link_libraries(fovea_skills PUBLIC fovea_operators fovea_hw fovea_engine PRIVATE spdlog::spdlog)
  fovea_warnings(fovea_skills)
endif()

# ---- fovea_sequencer: task nets, agenda interpreter, knowledge base, planner (sequencer/planner/) ----
file(GLOB_RECURSE FOVEA_SEQUENCER_SOURCES CONFIGURE_DEPENDS sequencer/*.cpp)
if(FOVEA_SEQUENCER_SOURCES)
  add_library(fovea_sequencer SHARED ${FOVEA_SEQUENCER_SOURCES})
  add_library(fovea::sequencer ALIAS fovea_sequencer)
  target_link_libraries(fovea_sequencer PUBLIC fovea_engine PRIVATE fovea_robot spdlog::spdlog Threads::Threads)
  if(TARGET fovea_skills)
    target_link_libraries(fovea_sequencer PUBLIC fovea_skills)
  endif()
  fovea_warnings(fovea_sequencer)
endif()
# The planner's grounding, heuristics and searches are optimised in every build type, like the
# renderer above: unoptimised (-O0), A* with LM-cut on blocks instance-1..12 takes 14x the CPU time.
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(sequencer/planner/grounding.cpp sequencer/planner/heuristics.cpp
    sequencer/planner/search.cpp PROPERTIES COMPILE_OPTIONS "-O2")
endif()

# ---- fovea CLI ----
file(GLOB FOVEA_TOOL_SOURCES CONFIGURE_DEPENDS tools/*.cpp)
add_executable(fovea ${FOVEA_TOOL_SOURCES})
target_link_libraries(fovea PRIVATE fovea_operators fovea_hw fovea_engine spdlog::spdlog
  opencv_imgproc opencv_imgcodecs)
foreach(layer fovea_skills fovea_sequencer)
  if(TARGET ${layer})
    target_link_libraries(fovea PRIVATE ${layer})
  endif()
endforeach()
# `fovea eval-track` runs OpenCV's KCF and CSRT (contrib tracking) and CamShift (video) as baselines.
target_link_libraries(fovea PRIVATE opencv_tracking opencv_video)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
target_include_directories(fovea SYSTEM PRIVATE ${CLI11_INCLUDE_DIR})
fovea_warnings(fovea)

if(FOVEA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

include(cmake/FoveaInstall.cmake)
