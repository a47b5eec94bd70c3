# Packaging test (STYLE §10): install Fovea into a scratch prefix, build the out-of-tree plugin in
# tests/package/plugin/ with find_package(fovea), and run a graph that uses its node through the
# installed CLI. Included from tests/CMakeLists.txt.
# The root includes cmake/FoveaInstall.cmake, which declares FOVEA_INSTALL, after tests/: on a
# first configure the option is not set yet, so fall back to its default.
if(DEFINED FOVEA_INSTALL)
  set(fovea_install_rules ${FOVEA_INSTALL})
else()
  set(fovea_install_rules ${FOVEA_TOP_LEVEL})
endif()
if(NOT fovea_install_rules)
  return()
endif()

add_test(NAME package.install_and_plugin
  COMMAND ${CMAKE_COMMAND}
    -DFOVEA_SOURCE_DIR=${PROJECT_SOURCE_DIR}
    -DFOVEA_BUILD_DIR=${PROJECT_BINARY_DIR}
    -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/package
    -DGENERATOR=${CMAKE_GENERATOR}
    -DMAKE_PROGRAM=${CMAKE_MAKE_PROGRAM}
    -DCXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DMODULE_SUFFIX=${CMAKE_SHARED_MODULE_SUFFIX}
    -DBUILD_TYPE=${CMAKE_BUILD_TYPE}
    "-DCXX_FLAGS=${CMAKE_CXX_FLAGS}"
    -P ${CMAKE_CURRENT_LIST_DIR}/run_package_test.cmake)
set_tests_properties(package.install_and_plugin PROPERTIES LABELS package TIMEOUT 600)
