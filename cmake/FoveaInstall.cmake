# Install rules and the exported package (STYLE §10): another project does `find_package(fovea)`
# and links fovea::engine (and fovea::operators) to build its own operators as a plugin.
# Installs only when Fovea is the top-level project, or when FOVEA_INSTALL is ON.

option(FOVEA_INSTALL "Generate install rules and the fovea CMake package" ${FOVEA_TOP_LEVEL})
if(NOT FOVEA_INSTALL)
  return()
endif()

include(CMakePackageConfigHelpers)

set(FOVEA_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/fovea)

# Consumers see fovea::engine, fovea::robot (robot description), fovea::operators, fovea::hw (device nodes, back-ends, the
# simulator) and fovea::fovea (the CLI), the same names as the ALIAS targets inside this build.
set_target_properties(fovea_engine PROPERTIES EXPORT_NAME engine)
set_target_properties(fovea_operators PROPERTIES EXPORT_NAME operators)
set_target_properties(fovea_robot PROPERTIES EXPORT_NAME robot)
set_target_properties(fovea_hw PROPERTIES EXPORT_NAME hw)
set_target_properties(fovea PROPERTIES EXPORT_NAME fovea)

# The skill server and the sequencer, when this build has them (the CLI links them).
set(FOVEA_LAYER_TARGETS)
foreach(layer skills sequencer)
  if(TARGET fovea_${layer})
    set_target_properties(fovea_${layer} PROPERTIES EXPORT_NAME ${layer})
    list(APPEND FOVEA_LAYER_TARGETS fovea_${layer})
  endif()
endforeach()

install(TARGETS fovea_engine fovea_robot fovea_operators fovea_hw ${FOVEA_LAYER_TARGETS} fovea
  EXPORT foveaTargets
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})

# Headers keep their repository paths under include/fovea/ ("engine/graph.hpp"), which is the
# INSTALL_INTERFACE include directory of fovea_engine.
foreach(dir engine robot operators hw skills sequencer)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/
    DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fovea/${dir}
    FILES_MATCHING PATTERN "*.hpp")
endforeach()

install(EXPORT foveaTargets NAMESPACE fovea:: DESTINATION ${FOVEA_CMAKE_DIR})

configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/foveaConfig.cmake.in
  ${PROJECT_BINARY_DIR}/foveaConfig.cmake
  INSTALL_DESTINATION ${FOVEA_CMAKE_DIR})
# 0.x: a new minor version may change the node contract, so only the same minor is compatible.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/foveaConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/foveaConfig.cmake ${PROJECT_BINARY_DIR}/foveaConfigVersion.cmake
  DESTINATION ${FOVEA_CMAKE_DIR})

if(IS_DIRECTORY ${PROJECT_SOURCE_DIR}/graphs)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/graphs/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fovea/graphs)
endif()
