#pragma once
// Rewire scripts of golden cases (issue 3): `rewire.jsonl` holds control requests (DESIGN §8),
// one per line, each with an "at" key — the number of waves completed before it runs:
//   {"at": 4, "op": "param.set", "args": {"node": "seg", "param": "open", "value": false}}
//   {"at": 8, "op": "graph.apply", "args": {"path": "behaviours/track.json"}}
// In deterministic mode the runtime calls the runner between two waves, so the switch happens at
// the same wave on every run. Replies are written to a JSON lines file that the case compares.

#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <vector>

#include "engine/diagnostic.hpp"
#include "engine/packet.hpp"

namespace fovea {
class Runtime;
class Registry;
namespace control {
class ControlServer;
struct Session;
}  // namespace control
}  // namespace fovea

namespace fovea::cli {

struct RewireStep {
  int64_t at = 0;
  int line = 0;
  json request;  // the line without "at"; "id" defaults to the line number
};

struct RewireScript {
  std::vector<RewireStep> steps;  // in file order; "at" never decreases
  // Parses the file; every problem is reported with its line and column.
  static std::optional<RewireScript> load(const std::filesystem::path& file, Diagnostics& errors);
};

class RewireRunner {
 public:
  RewireRunner(const RewireScript& script, Runtime& rt, const Registry& registry, const std::filesystem::path& case_dir,
               const std::filesystem::path& replies);
  ~RewireRunner();
  // After the run: false when a step never ran (the graph ended before its wave).
  bool finish();
  const std::string& problem() const { return problem_; }

 private:
  void at_boundary(int64_t waves);
  const RewireScript& script_;
  std::unique_ptr<control::ControlServer> server_;
  std::unique_ptr<control::Session> session_;
  std::ofstream replies_;
  size_t next_ = 0;
  std::string problem_;
};

}  // namespace fovea::cli
