#pragma once
// Edits and transactions on a running graph (DESIGN §6, §8). An edit has the same JSON shape
// everywhere — control socket, rewire scripts in golden tests, the C++ API:
//   {"op": "add_node", "id", "type", "params"}     {"op": "remove_node", "id"}
//   {"op": "connect", "from": "a.out", "to": "b.in"} {"op": "disconnect", "from", "to"}
//   {"op": "set_param", "node", "param", "value"}   {"op": "set_lifecycle", "node", "state"}
//   {"op": "apply", "graph": {...}}  or  {"op": "apply", "path": "..."}, optionally "args": {...}
// Runtime::transact validates the edits in order against the state the earlier ones produce,
// prepares new nodes off the hot path, and commits at a wave boundary: all or nothing.

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostic.hpp"
#include "engine/graph.hpp"

namespace fovea {

struct Edit {
  enum class Op { add_node, remove_node, connect, disconnect, set_param, set_lifecycle, apply };
  Op op = Op::add_node;
  std::string id;                // add_node, remove_node; the node of set_param / set_lifecycle
  std::string type;              // add_node
  json params = json::object();  // add_node
  PortRef from, to;              // connect, disconnect
  std::string param;             // set_param
  json value;                    // set_param
  std::string state;             // set_lifecycle: "active", "inactive" or "reset"
  json graph;                    // apply: an inline graph (null when `path` is used)
  std::string path;              // apply: a graph file, relative to TxOptions::base_dir
  // apply: values of ${name} placeholders for this graph, over the running graph's own (a
  // skill's arguments: `{"objects": [...]}`); they do not stay with the running graph.
  json args = json::object();
  // apply (C++ API only): a graph already loaded and merged, e.g. the skill server's composition
  // of the active behaviours; used instead of `graph` / `path`, `args` do not apply to it.
  std::shared_ptr<const GraphSpec> spec;
};
const char* to_string(Edit::Op op);
json to_json(const Edit& e);

// Parses one edit; on failure appends diagnostics whose pointers start with `pointer`.
std::optional<Edit> parse_edit(const json& j, const std::string& pointer, Diagnostics& errors);
// Parses an array of edits; every problem is reported.
std::optional<std::vector<Edit>> parse_edits(const json& j, const std::string& pointer, Diagnostics& errors);

struct TxOptions {
  bool dry_run = false;                // validate and report; change nothing
  std::filesystem::path base_dir;      // relative paths (apply.path, inline graphs); empty: the graph's directory
  // When not empty, every file a transaction reads or names (apply.path, includes, path
  // parameters) must lie inside one of these directories (DESIGN §8); else code "forbidden".
  std::vector<std::filesystem::path> allowed_roots;
};

struct TxResult {
  bool ok = false;
  bool dry_run = false;
  uint64_t epoch = 0;     // the epoch after the transaction (unchanged when it failed or was a dry run)
  std::string code;       // when !ok: invalid_graph, not_found, conflict, forbidden, bad_request, internal
  int failed_edit = -1;   // index of the edit that failed; -1 when the whole result failed
  Diagnostics errors;     // every problem found
  // What the commit changed (also the payload of the graph.changed event):
  // {"epoch", "added": [ids], "removed": [ids], "replaced": [ids], "reset": [ids],
  //  "updated": [{"node", "params": {...}}], "connected": ["a.out->b.in"], "disconnected": [...],
  //  "lifecycle": [{"node", "state"}]}
  json diff = json::object();
  std::string message() const;  // one sentence naming the failed edit and its first problem
  json to_json() const;          // {"ok", "dry_run", "epoch", "diff"} or {"ok": false, "code", ...}
};

}  // namespace fovea
