# Whole-program checks that are not discovered gtest cases (included from tests/CMakeLists.txt).
#
#   schema.graph_files     `fovea schema` accepts every graph file of graphs/, tests/golden/ and
#                          tests/cli/data/, and rejects the bad graphs a schema can catch
#                          (tests/schema/check_schema.py)
#   golden.cases           `fovea test` over every case folder of tests/golden/
#   golden.detects_change  an altered expected file makes `fovea test` fail with a diff; --update
#                          makes it pass again (tests/golden/detects_change_test.cpp)

# The Debian python3-jsonschema package belongs to the system interpreter, not to a virtualenv
# that may come first on PATH.
set(FOVEA_SYSTEM_PYTHON /usr/bin/python3)
if(EXISTS ${FOVEA_SYSTEM_PYTHON})
  add_test(NAME schema.graph_files
           COMMAND ${FOVEA_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/schema/check_schema.py
                   $<TARGET_FILE:fovea> ${PROJECT_SOURCE_DIR})
  set_tests_properties(schema.graph_files PROPERTIES TIMEOUT 120)
else()
  message(STATUS "fovea: ${FOVEA_SYSTEM_PYTHON} not found, test schema.graph_files not registered")
endif()

# A case is a folder of tests/golden/ holding a graph.json.
file(GLOB FOVEA_GOLDEN_ENTRIES LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/*)
set(FOVEA_GOLDEN_CASES)
foreach(entry IN LISTS FOVEA_GOLDEN_ENTRIES)
  if(IS_DIRECTORY ${entry} AND EXISTS ${entry}/graph.json)
    list(APPEND FOVEA_GOLDEN_CASES ${entry})
  endif()
endforeach()
if(FOVEA_GOLDEN_CASES)
  add_test(NAME golden.cases COMMAND $<TARGET_FILE:fovea> test ${FOVEA_GOLDEN_CASES})
  set_tests_properties(golden.cases PROPERTIES TIMEOUT 300)
endif()

add_executable(fovea_golden_change_test ${CMAKE_CURRENT_SOURCE_DIR}/golden/detects_change_test.cpp)
target_link_libraries(fovea_golden_change_test PRIVATE fovea_test_support GTest::gtest_main)
target_compile_definitions(fovea_golden_change_test PRIVATE
  FOVEA_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FOVEA_BUILD_DIR="${PROJECT_BINARY_DIR}")
fovea_warnings(fovea_golden_change_test)
add_dependencies(fovea_golden_change_test fovea)
add_test(NAME golden.detects_change COMMAND fovea_golden_change_test)
set_tests_properties(golden.detects_change PROPERTIES ENVIRONMENT "${FOVEA_TEST_ENV}" TIMEOUT 120)
