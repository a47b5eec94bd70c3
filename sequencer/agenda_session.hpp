#pragma once
// The sequencer with the engine and the simulator (DESIGN §9–10): a scenario world, the robot's
// base behaviour (graphs/behaviours/robot.json), the skill server and its bridge, the task nets
// and the agenda, stepped at every wave boundary of a deterministic run on the virtual clock.
// What `fovea agenda TASKNETS --scenario S` runs, and the scenario tests of the sequencer.
//
// One boundary: the skills' events since the last one (and the bridge's refusals) go to
// Agenda::step(now) with now = the last wave's stamp; the commands it returns are carried out
// by the bridge at once (each activation one transaction, committed inline between two waves).
// A `(plan ...)` job is waited for before the next boundary, so planning takes no virtual time
// and the trace does not depend on the machine's speed. Spoken orders (`speech.heard`) become
// agenda entries at the boundary that brings them.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "engine/diagnostic.hpp"
#include "engine/graph.hpp"
#include "sequencer/agenda.hpp"
#include "sequencer/spoken_orders.hpp"

namespace fovea::seq {

struct SessionOptions {
  std::filesystem::path root;      // the repository: skills/, graphs/behaviours/robot.json
  std::filesystem::path scenario;  // a simulator scenario file
  std::vector<std::filesystem::path> tasknets;
  std::filesystem::path domain;  // PDDL domain for (plan ...); empty: no planner (a plan step fails)
  std::string world = "sim";     // the name sim.* nodes find the world under
  std::string base = "graphs/behaviours/robot.json";
  // What people say to the robot: a speech.script file ("seconds<TAB>sentence" lines) feeding
  // the base's hw.speech `heard` input as node "ears"; each sentence is a spoken order
  // (spoken_orders.hpp). Empty: none. The run then lasts until it has heard every sentence.
  std::filesystem::path heard;
  // skill → behaviour file replacing its declared one (tests that adjust one parameter)
  std::map<std::string, std::filesystem::path> behaviours;
};

class AgendaSession {
 public:
  // Loads everything; problems go to `errors` (file:line:col or JSON pointer) and the result is
  // nullptr. Only one session per world name may be open at a time.
  static std::unique_ptr<AgendaSession> open(const SessionOptions& options, Diagnostics& errors);
  ~AgendaSession();

  Agenda& agenda();
  KnowledgeBase& kb();
  const TaskNetLibrary& raps() const;
  double duration() const;  // the scenario's
  // The spoken orders heard so far (SessionOptions::heard), in order.
  const std::vector<SpokenOrder>& spoken() const;

  // Runs the engine until every agenda entry has ended or the virtual clock reaches `until`
  // (≤ 0: the scenario's duration). `progress` sees every new trace entry as it happens.
  // Returns the virtual time it stopped at.
  double run(double until = 0, const std::function<void(const TraceEntry&)>& progress = {});

 private:
  struct Impl;
  explicit AgendaSession(std::unique_ptr<Impl> impl);
  // open() once everything has loaded: the world, the engine, the skill server, the agenda.
  static std::unique_ptr<AgendaSession> finish_open(std::unique_ptr<Impl> s, const SessionOptions& o, GraphSpec base);
  std::unique_ptr<Impl> impl_;
};

}  // namespace fovea::seq
