# Benchmarks (DESIGN §12): Google Benchmark executables named bench_*, run by `tools/dev bench`
# from the release build, never by ctest. docs/benchmarks.md says what each measures.
find_package(benchmark REQUIRED)

function(fovea_benchmark name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE fovea_operators fovea_engine benchmark::benchmark TBB::tbb
    opencv_core opencv_imgproc)
  fovea_warnings(${name})
endfunction()

fovea_benchmark(bench_framework)
fovea_benchmark(bench_threshold_morph)

# Live rewiring and the control socket (issue 3). Their frames come from ../shared/data when it
# is there (bench_support.hpp camera_frames(); FOVEA_SHARED_DATA overrides the folder).
foreach(name bench_rewire bench_control)
  fovea_benchmark(${name})
  target_link_libraries(${name} PRIVATE opencv_videoio)
  target_compile_definitions(${name} PRIVATE FOVEA_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data")
endforeach()

# The simulated camera's renderer (issue 4); its scenarios come from graphs/scenarios/.
fovea_benchmark(bench_render)
target_link_libraries(bench_render PRIVATE fovea_hw)
target_compile_definitions(bench_render PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The contour tracker (issue 7) beside OpenCV's Canny + distance transform; TUD-Campus frames.
fovea_benchmark(bench_hausdorff)
target_link_libraries(bench_hausdorff PRIVATE opencv_videoio)
target_compile_definitions(bench_hausdorff PRIVATE FOVEA_SHARED_DATA_DIR="${PROJECT_SOURCE_DIR}/../shared/data"
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# Colour threshold and blob extraction (issue 6); the colour table comes from graphs/models/.
fovea_benchmark(bench_color_threshold)
target_compile_definitions(bench_color_threshold PRIVATE FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
