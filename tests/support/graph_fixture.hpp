#pragma once
// Builds validated graphs from JSON text for engine tests, with builtin and test node types.

#include <gtest/gtest.h>

#include "engine/graph.hpp"
#include "engine/runtime.hpp"
#include "operators/register.hpp"
#include "tests/support/test_nodes.hpp"

namespace fovea::testing {

inline Registry& test_registry() {
  static Registry r = [] {
    Registry reg;
    register_builtin_operators(reg);
    register_test_nodes(reg);
    return reg;
  }();
  return r;
}

// Parses and validates; fails the test (and returns an empty graph) on any diagnostic.
inline GraphSpec graph_from(const std::string& text, const std::filesystem::path& dir = std::filesystem::temp_directory_path()) {
  LoadResult r = load_graph_text(text, "test.json", dir);
  if (r.ok()) r.errors = validate_graph(r.graph, test_registry());
  for (const auto& e : r.errors) ADD_FAILURE() << format(e);
  return r.graph;
}

inline Diagnostics problems_of(const std::string& text) {
  LoadResult r = load_graph_text(text, "test.json", std::filesystem::temp_directory_path());
  if (r.ok()) r.errors = validate_graph(r.graph, test_registry());
  return r.errors;
}

}  // namespace fovea::testing
