# libFuzzer targets, one per parser (DESIGN §12). Built by the `fuzz` preset (clang, ASan + UBSan)
# and run by `tools/dev fuzz [SECONDS]`; `ctest --preset fuzz` replays each seed corpus once.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FOVEA_BUILD_FUZZ needs clang for libFuzzer: use `cmake --preset fuzz`")
endif()

# Everything the fuzz preset builds: the fuzz targets and the libraries they link, nothing else.
add_custom_target(fuzz_all)

# fovea_fuzz_target(NAME): NAME.cpp defines LLVMFuzzerTestOneInput; seeds in corpus/NAME/.
function(fovea_fuzz_target name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE fovea_operators fovea_engine)
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  fovea_warnings(${name})
  add_dependencies(fuzz_all ${name})
  add_test(NAME fuzz.${name}.corpus COMMAND ${name} -runs=0 ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
  set_tests_properties(fuzz.${name}.corpus PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

fovea_fuzz_target(fuzz_graph_loader)
fovea_fuzz_target(fuzz_control_request)
fovea_fuzz_target(fuzz_ptu_reply)
target_link_libraries(fuzz_ptu_reply PRIVATE fovea_hw)
if(TARGET fovea_sequencer)
  foreach(target fuzz_pddl fuzz_sexpr fuzz_tasknet)
    fovea_fuzz_target(${target})
    target_link_libraries(${target} PRIVATE fovea_sequencer)
  endforeach()
endif()
