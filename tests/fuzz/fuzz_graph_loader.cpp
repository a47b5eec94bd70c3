// Fuzz target for graph files (DESIGN §4, §12): loading and validating any text reports problems
// as diagnostics with a JSON pointer; it never crashes, hangs, leaks or throws.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/graph.hpp"
#include "operators/register.hpp"

namespace {

const fovea::Registry& builtin_registry() {
  static const fovea::Registry registry = [] {
    fovea::Registry r;
    fovea::register_builtin_operators(r);
    return r;
  }();
  return registry;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view text(reinterpret_cast<const char*>(data), size);
  // No try/catch: an exception escaping the loader is a bug the fuzzer should report.
  fovea::LoadResult result = fovea::load_graph_text(text, "fuzz.json", "/tmp");
  if (result.ok()) (void)fovea::validate_graph(result.graph, builtin_registry());
  return 0;
}
