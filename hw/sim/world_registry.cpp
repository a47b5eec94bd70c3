#include "hw/sim/world_registry.hpp"

#include <map>
#include <mutex>

#include "engine/node.hpp"

namespace fovea::sim {

namespace {
std::mutex& registry_mutex() {
  static std::mutex mu;
  return mu;
}
std::map<std::string, std::shared_ptr<World>>& worlds() {
  static std::map<std::string, std::shared_ptr<World>> w;
  return w;
}
}  // namespace

void register_world(const std::string& name, std::shared_ptr<World> world) {
  std::lock_guard lock(registry_mutex());
  worlds()[name] = std::move(world);
}

void unregister_world(const std::string& name) {
  std::lock_guard lock(registry_mutex());
  worlds().erase(name);
}

std::shared_ptr<World> find_world(const std::string& name) {
  std::lock_guard lock(registry_mutex());
  auto it = worlds().find(name);
  return it == worlds().end() ? nullptr : it->second;
}

std::shared_ptr<World> find_or_load_world(const std::string& name, const std::filesystem::path& scenario) {
  std::lock_guard lock(registry_mutex());
  auto it = worlds().find(name);
  if (it != worlds().end()) return it->second;
  if (scenario.empty())
    throw ConfigError("no simulated world named \"" + name +
                      "\": run the graph with `fovea sim SCENARIO GRAPH` or set the `scenario` parameter");
  ScenarioResult r = load_scenario(scenario);
  if (!r.ok()) {
    std::string msg = "scenario " + scenario.string() + " has errors:";
    for (const auto& e : r.errors) msg += "\n  " + format(e);
    throw ConfigError(msg);
  }
  auto world = std::make_shared<World>(std::move(r.scenario));
  worlds()[name] = world;
  return world;
}

}  // namespace fovea::sim
