# An out-of-tree operator plugin, built against an installed Fovea: the template for a project
# that adds its own node types (docs/building.md). `fovea run GRAPH --plugin fovea_example_plugin.so`.
cmake_minimum_required(VERSION 3.22)
project(fovea_example_plugin LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(fovea REQUIRED)

# A MODULE library is loaded with dlopen, never linked; it uses the engine the CLI already loaded.
add_library(fovea_example_plugin MODULE invert.cpp)
set_target_properties(fovea_example_plugin PROPERTIES PREFIX "")
target_link_libraries(fovea_example_plugin PRIVATE fovea::engine)
