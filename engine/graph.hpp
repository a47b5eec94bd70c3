#pragma once
// Graph files (DESIGN §4): loading with includes, overrides, removals and placeholders, and
// validation against the registry that reports every problem at once, before anything runs.

#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "engine/diagnostic.hpp"
#include "engine/packet.hpp"
#include "engine/params.hpp"
#include "engine/registry.hpp"

namespace fovea {

inline constexpr int kGraphFormatVersion = 1;

struct NodeDecl {
  std::string id;
  std::string type;
  json params = json::object();  // as written (after overrides); validation completes them
  std::string file;              // file that declared the node (for messages)
  std::string pointer;           // JSON pointer of the node in that file
  std::map<std::string, ParamOrigin> param_origin;
  std::filesystem::path base_dir;  // directory of `file`: the node's NodeEnv::graph_dir
};

struct PortRef {
  std::string node, port;
  std::string str() const { return node + "." + port; }
};

struct EdgeDecl {
  PortRef from, to;
  std::string file, pointer;
};

struct GraphSpec {
  std::string name;
  std::string file;                          // top-level file ("" for inline graphs)
  std::map<std::string, NodeDecl> nodes;     // by id
  std::vector<EdgeDecl> edges;
  // Placeholder values the graph was loaded with (--arg, a golden case's ${out}): graphs applied
  // to it later by a transaction are loaded with the same values.
  std::map<std::string, json> args;
  json to_json() const;                      // canonical form (graph.get, fovea test diffs)
};

struct LoadOptions {
  std::map<std::string, json> args;  // values of ${name} placeholders (override "args" defaults)
  // --set node.param=value overrides, applied after includes; value is JSON or a bare string.
  std::vector<std::pair<std::string, json>> sets;
};

struct LoadResult {
  GraphSpec graph;
  Diagnostics errors;
  bool ok() const { return errors.empty(); }
};

// Reads a graph file with its includes. Syntax errors carry line and column; the rest a pointer.
LoadResult load_graph_file(const std::filesystem::path& file, const LoadOptions& options = {});
// Same, for text already in memory; `file_name` is used in messages and `base_dir` for paths.
LoadResult load_graph_text(std::string_view text, const std::string& file_name,
                           const std::filesystem::path& base_dir, const LoadOptions& options = {});

// Checks the graph against the registry: node types, parameters, ports, edge types, trigger
// cycles, one source per node, connected inputs. Fills in default parameters and resolves paths.
// Every problem is reported, not only the first.
Diagnostics validate_graph(GraphSpec& graph, const Registry& registry);

// Load + validate in one call.
LoadResult load_and_validate(const std::filesystem::path& file, const Registry& registry,
                             const LoadOptions& options = {});

// Strict JSON: duplicate object keys are errors; syntax errors give line and column.
struct JsonError {
  std::string message;
  std::string pointer;
  int line = 0, column = 0;
};
bool parse_json_strict(std::string_view text, json& out, std::vector<JsonError>& errors);

}  // namespace fovea
