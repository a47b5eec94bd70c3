#pragma once
// Node types for engine tests: counters, pass-through, blocking and rendezvous nodes, a failing
// node and a collecting sink. Registered only by tests (register_test_nodes), never by `fovea`.
//
//   test.counter  file source; params count (10), rate (0 Hz); out: json {"n", "src"}
//   test.live     live source; param period (0.1 s); out: json {"n", "src"}
//   test.pass     in → out unchanged (any)
//   test.add      a (json, trigger) + b (json, trigger, optional) + bias (json, latest)
//                 → out: json {"a", "b", "bias"} (the n values; null when absent)
//   test.block    in → out once the named TestGate lets it through
//   test.meet     in → out after meeting its partner inside process() (proves parallelism)
//   test.fail     in → out, throws on every `every`-th call
//   test.collect  sink; keeps every packet under its `name` in the Collector
//   test.stamp    json in → out with [id, generation] appended to "trail" (torn-frame oracle)
//   test.latch    forwards; configure() waits for a pass of the TestGate `latch`
//   test.configfail forwards; configure() throws (fail) or activate() throws (fail_activate)
//   test.actuator sink with a 0.25 s command deadline; logs commands and safe actions
//   test.command  live source of scripted twist / PTU commands, then silence

#include <condition_variable>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "engine/registry.hpp"

namespace fovea::testing {

void register_test_nodes(Registry& r);

// A gate test code opens; test.block nodes wait on it. open() lets everything through;
// allow(n) lets n more calls through.
class TestGate {
 public:
  static TestGate& get(const std::string& name);
  void allow(int n);
  void open();
  void reset();
  // Blocks until a pass is available; false after `timeout_s`.
  bool pass(double timeout_s);
  int waiting() const;
  void wait_for_waiting(int n);

 private:
  mutable std::mutex mu_;
  std::condition_variable cv_;
  int credits_ = 0;
  int waiting_ = 0;
  bool open_ = false;
};

// Two test.meet nodes wait for each other: both arrive or both time out.
class Rendezvous {
 public:
  static Rendezvous& get();
  bool meet(const std::string& me, const std::string& partner, double timeout_s);
  void reset();

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, int> arrived_;
};

// Packets seen by test.collect sinks, by sink name.
class Collector {
 public:
  static Collector& get();
  void add(const std::string& name, const Packet& p);
  std::vector<Packet> packets(const std::string& name);
  std::vector<int64_t> seqs(const std::string& name);
  // Blocks until the sink `name` holds at least n packets.
  void wait_for(const std::string& name, size_t n);
  void reset();

 private:
  std::mutex mu_;
  std::condition_variable cv_;
  std::map<std::string, std::vector<Packet>> seen_;
};

// What test.actuator nodes did, in order ("<id> cmd <n>", "<id> none", "<id> safe <reason>").
class ActuatorLog {
 public:
  static ActuatorLog& get();
  void add(std::string line);
  std::vector<std::string> lines();
  void reset();

 private:
  std::mutex mu_;
  std::vector<std::string> lines_;
};

}  // namespace fovea::testing
