# Whole-program checks that are not discovered gtest cases (included from tests/CMakeLists.txt).
#
#   schema.graph_files     `fovea schema` accepts every graph file of graphs/ and tests/golden/ and
#                          rejects the bad graphs a schema can catch (tests/schema/check_schema.py)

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
