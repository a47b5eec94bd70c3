#include "tools/cli.hpp"

#include <iostream>

#include "engine/params.hpp"
#include "hw/register.hpp"
#include "operators/register.hpp"

namespace fovea::cli {

Registry make_registry(const GlobalOptions& g) {
  Registry r;
  register_builtin_operators(r);
  register_hw_nodes(r);
  for (const auto& p : g.plugins) {
    try {
      load_plugin(r, p);
    } catch (const std::exception& e) {
      std::cerr << "fovea: " << e.what() << "\n";
      throw ExitWith{kUsage};
    }
  }
  return r;
}

std::pair<std::string, json> parse_assignment(const std::string& text, const char* flag) {
  auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    std::cerr << "fovea: " << flag << " \"" << text << "\" is not of the form name=value\n";
    throw ExitWith{kUsage};
  }
  std::string value = text.substr(eq + 1);
  json v = json::parse(value, nullptr, false);
  if (v.is_discarded()) v = value;  // a bare word is a string: --set seg.space=ncc
  return {text.substr(0, eq), v};
}

void GraphOptions::add_to(CLI::App* app) {
  app->add_option("--arg", args, "value of a ${name} placeholder in the graph (repeatable)")->type_name("NAME=VALUE");
  app->add_option("--set", sets, "override a node parameter (repeatable); VALUE is JSON or a bare string")
      ->type_name("NODE.PARAM=VALUE");
}

LoadOptions GraphOptions::load_options() const {
  LoadOptions o;
  for (const auto& a : args) {
    auto [k, v] = parse_assignment(a, "--arg");
    o.args[k] = v;
  }
  for (const auto& s : sets) o.sets.push_back(parse_assignment(s, "--set"));
  return o;
}

void print_diagnostics(const Diagnostics& d) {
  for (const auto& e : d) std::cerr << format(e) << "\n";
  if (d.size() > 1) std::cerr << d.size() << " problems\n";
}

std::optional<GraphSpec> load_checked(const std::string& file, const Registry& registry, const GraphOptions& options) {
  LoadResult r = load_and_validate(file, registry, options.load_options());
  if (!r.ok()) {
    print_diagnostics(r.errors);
    return std::nullopt;
  }
  return std::move(r.graph);
}

std::unique_ptr<Runtime> make_runtime(const Registry& registry, GraphSpec graph, const RunOptions& options,
                                      const std::string& file) {
  try {
    return std::make_unique<Runtime>(registry, std::move(graph), options);
  } catch (const ConfigError& e) {
    std::cerr << file << ": cannot configure " << e.what() << "\n";
    return nullptr;
  }
}

}  // namespace fovea::cli
