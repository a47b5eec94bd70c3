#pragma once
// Shared pieces of the `fovea` command line: exit codes, the registry with plugins, loading a
// graph with --arg/--set, printing diagnostics.

#include <CLI/CLI.hpp>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/graph.hpp"
#include "engine/runtime.hpp"
#include "engine/registry.hpp"

namespace fovea::cli {

// Exit codes (issue #2): 0 ok, 1 runtime failure, 2 usage or validation error.
enum Exit : int { kOk = 0, kRuntimeFailure = 1, kUsage = 2 };

// Raised by a subcommand to end with a code; main prints nothing more.
struct ExitWith {
  int code;
};

struct GlobalOptions {
  std::vector<std::string> plugins;
  std::string log_level = "warn";
};

// Builtin operators plus every --plugin library. Exits 2 with a message when a plugin fails.
Registry make_registry(const GlobalOptions& g);

// "name=value" pairs from --arg and --set: the value is JSON when it parses, else a string.
std::pair<std::string, json> parse_assignment(const std::string& text, const char* flag);

struct GraphOptions {
  std::vector<std::string> args;  // name=value
  std::vector<std::string> sets;  // node.param=value
  void add_to(CLI::App* app);
  LoadOptions load_options() const;
};

// Prints each diagnostic to stderr as "file:line:col: /pointer: message".
void print_diagnostics(const Diagnostics& d);

// Loads and validates a graph file with --arg/--set; prints every problem and returns nullopt.
std::optional<GraphSpec> load_checked(const std::string& file, const Registry& registry, const GraphOptions& options);
// Builds the runtime; a node that cannot configure is reported as "FILE: cannot configure ..."
// and nullptr returned (the caller exits 2).
std::unique_ptr<Runtime> make_runtime(const Registry& registry, GraphSpec graph, const RunOptions& options,
                                      const std::string& file);

// Subcommands.
void add_run(CLI::App& app, GlobalOptions& g);
void add_eval_recognition(CLI::App& app, GlobalOptions& g);
void add_validate(CLI::App& app, GlobalOptions& g);
void add_ops(CLI::App& app, GlobalOptions& g);
void add_schema(CLI::App& app, GlobalOptions& g);
void add_dot(CLI::App& app, GlobalOptions& g);
void add_test(CLI::App& app, GlobalOptions& g);
void add_serve(CLI::App& app, GlobalOptions& g);
void add_ctl(CLI::App& app, GlobalOptions& g);
void add_sim(CLI::App& app, GlobalOptions& g);
void add_eval_track(CLI::App& app, GlobalOptions& g);
void add_plan(CLI::App& app, GlobalOptions& g);
void add_agenda(CLI::App& app, GlobalOptions& g);

}  // namespace fovea::cli
