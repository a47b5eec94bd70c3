#pragma once
// The pure part of a transaction: edits applied to a copy of the graph, each checked against the
// state the earlier ones produced, then the whole result validated; and the difference between
// two graphs by node id, type and parameters (what a commit must do to the running nodes).

#include <map>
#include <set>
#include <string>
#include <vector>

#include "engine/transaction.hpp"

namespace fovea {

struct EditOutcome {
  GraphSpec graph;                                // the graph after every edit, validated
  std::map<std::string, std::string> lifecycle;  // node → requested state (the last request wins)
  Diagnostics errors;
  int failed_edit = -1;
  std::string code;  // set when errors is not empty
  bool ok() const { return errors.empty(); }
};

EditOutcome apply_edits(const GraphSpec& current, const std::vector<Edit>& edits, const Registry& registry,
                        const TxOptions& options);

struct GraphDiff {
  std::vector<std::string> added, removed;
  std::vector<std::string> replaced;  // type changed, or a parameter that is not dynamic changed
  std::vector<std::string> updated;   // only dynamic parameters changed: Node::update keeps its state
  std::vector<std::string> connected, disconnected;  // "a.out->b.in"
  bool nodes_changed() const { return !added.empty() || !removed.empty() || !replaced.empty() || !updated.empty(); }
  bool empty() const { return !nodes_changed() && connected.empty() && disconnected.empty(); }
};
GraphDiff diff_graphs(const GraphSpec& from, const GraphSpec& to, const Registry& registry);

// True when `p` (made absolute and canonical as far as it exists) lies inside one of `roots`.
bool path_inside(const std::filesystem::path& p, const std::vector<std::filesystem::path>& roots);

}  // namespace fovea
