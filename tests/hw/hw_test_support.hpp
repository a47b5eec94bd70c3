#pragma once
// Shared by the hw tests: scenarios built from inline JSON next to the shipped robot description,
// and a registry with the hw node types.

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "engine/events.hpp"
#include "engine/registry.hpp"
#include "hw/register.hpp"
#include "hw/sim/scenario.hpp"
#include "operators/register.hpp"
#include "tests/support/harness.hpp"  // count_events

namespace fovea::testing {

inline std::filesystem::path source_dir() { return FOVEA_SOURCE_DIR; }

// A scenario from JSON text whose relative paths resolve in graphs/scenarios/ (so
// "../robots/b21.json" is the shipped B21). Fails the test on any diagnostic.
inline sim::Scenario scenario_from(const std::string& text) {
  auto r = sim::load_scenario_text(text, "inline.json", source_dir() / "graphs" / "scenarios");
  for (const auto& e : r.errors) ADD_FAILURE() << format(e);
  return r.scenario;
}

// An empty, dark world: black floor and ceiling, no ambient light, the B21 at the origin.
inline std::string dark_world(const std::string& robot_extra = "", const std::string& world_extra = "") {
  return R"({"fovea_scenario": 1, "name": "dark", "robot": {"description": "../robots/b21.json",
            "start": {"x": 0, "y": 0, "heading": 0})" +
         robot_extra + R"(}, "camera": {"noise": 0, "exposure": 0},
            "world": {"ambient": 0, "floor": "black", "ceiling": "black", "ceiling_height": 5)" +
         world_extra + "}}";
}

inline const Registry& hw_registry() {
  static const Registry registry = [] {
    Registry r;
    register_builtin_operators(r);
    register_hw_nodes(r);
    return r;
  }();
  return registry;
}

}  // namespace fovea::testing
