#pragma once
// The skill server: what the execution layer talks to (DESIGN §9, the paper's figure 4). A skill
// is a behaviour file (a graph with `${name}` placeholders for the skill's arguments) plus its
// interface; activating one adds its behaviour to the desired graph, deactivating removes it, and
// each change is ONE engine transaction (DESIGN §6), so the switch happens between two frames
// and nodes the old and new configurations share (the camera, the PTU, the base) keep running.
//
// The desired graph is the base behaviour (the robot: devices and camera, always running) plus
// the behaviours of every active skill, merged by node id. Two active skills that configure the
// same node differently are a conflict, reported before anything changes — the paper's rule that
// a resource has one owner at a time.
//
// Node events of a skill's behaviour — its own nodes, and the base nodes it wires to (the base's
// hw.speech for `say`) — become the skill's events by its rules: `object.found` from
// the search behaviour's classifier becomes `search.finished` and ends the skill. An ended skill
// is removed from the desired graph by the next settle(), which the owner calls between waves.
//
// Threading: the event bus calls in on wave threads (events are queued under a mutex); activate,
// deactivate and settle transact, so call them from the owner's thread, never from a node or an
// event handler. In deterministic mode call them inside Runtime::on_boundary (they commit inline).

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stop_token>
#include <string>
#include <thread>
#include <vector>

#include "engine/events.hpp"
#include "engine/runtime.hpp"
#include "engine/transaction.hpp"

namespace fovea::skills {

// How a node event of the behaviour shows up as the skill's event.
struct EventRule {
  std::string on;    // node event name, e.g. "object.found"
  std::string emit;  // the skill's event name, e.g. "search.finished"; empty: the same name
  enum class Then { keep, succeed, fail } then = Then::keep;  // keep running, or end the skill
};

struct SkillBinding {
  std::string name;                 // "search-object"
  std::filesystem::path behaviour;  // the behaviour graph file
  std::vector<std::string> args;    // placeholder names, in call order
  std::vector<EventRule> events;
};

struct SkillEvent {
  uint64_t activation = 0;
  std::string skill, name;  // name: the skill's event (after its rule)
  std::string node;         // the node that emitted it
  json payload;
  double stamp = 0;
  enum class End { none, succeeded, failed } end = End::none;
};

struct SkillResult {
  bool ok = false;
  uint64_t activation = 0;  // activate: the new activation's number (from 1)
  std::string message;      // when !ok: what went wrong and where
  TxResult tx;              // the transaction (its diff when ok)
};

class SkillServer {
 public:
  // `base`: the robot's behaviour, part of every desired graph (empty path: none), loaded once
  // here with `base_args` for its placeholders; a base that does not load makes every
  // activation fail with the reason.
  SkillServer(Runtime& runtime, const std::filesystem::path& base, const json& base_args = json::object());
  // A base already loaded: the graph `fovea serve` runs (its --arg values applied), or a session's
  // base with nodes of its own (the ears of `fovea agenda --heard`).
  SkillServer(Runtime& runtime, GraphSpec base);
  ~SkillServer();
  SkillServer(const SkillServer&) = delete;
  SkillServer& operator=(const SkillServer&) = delete;

  // A second binding of the same name replaces the first.
  void declare(SkillBinding binding);
  const SkillBinding* find(const std::string& name) const;

  // `args`: an array in the binding's order or an object by placeholder name.
  SkillResult activate(const std::string& skill, const json& args);
  SkillResult deactivate(uint64_t activation);
  // Deactivates every skill that ended since the last call (one transaction); ok when none did.
  SkillResult settle();
  // Back to the base behaviour alone.
  SkillResult deactivate_all();

  // Threaded runtimes: a thread that calls settle() whenever a skill ends (deterministic runs
  // call settle() themselves at a boundary instead).
  void start_settler();

  std::vector<uint64_t> active() const;
  // Skill events since the last call, in emission order.
  std::vector<SkillEvent> take_events();

 private:
  struct Activation {
    uint64_t id = 0;
    const SkillBinding* binding = nullptr;
    json args;                       // by placeholder name
    std::vector<std::string> nodes;  // nodes its behaviour brings beyond the base
    bool ended = false;
  };
  // Loads the base and every activation in `set`, merged; nullptr and `message` on a problem.
  std::shared_ptr<const GraphSpec> compose(std::vector<Activation>& set, std::string& message) const;
  SkillResult apply(std::vector<Activation> next);
  void on_event(const Event& e);

  Runtime& rt_;
  GraphSpec base_;
  std::string base_error_;  // why the base did not load ("" = it did)
  std::map<std::string, SkillBinding> bindings_;
  // One change (compose + transaction + new active_) at a time: `fovea serve` calls in from its
  // control thread and its agenda thread, the settler from its own. Taken before mu_, never
  // inside it; on_event takes only mu_, so events keep flowing while a transaction runs.
  std::mutex change_mu_;
  mutable std::mutex mu_;           // guards active_ (read by on_event) and events_
  std::vector<Activation> active_;  // in activation order
  std::vector<SkillEvent> events_;
  uint64_t next_id_ = 1;  // under change_mu_
  int subscription_ = 0;
  static constexpr const char* kNode = "skills";  // the node name of announced skill events
  std::mutex settle_mu_;
  std::condition_variable_any settle_cv_;
  std::jthread settler_;
};

}  // namespace fovea::skills
