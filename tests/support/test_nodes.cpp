#include "tests/support/test_nodes.hpp"

#include <chrono>

namespace fovea::testing {

namespace {

class Counter final : public Node {
 public:
  static constexpr Out<JsonValue> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("test.counter", "File source of numbered json packets.")
        .source(SourceKind::file)
        .output(kOut, "out", "{\"n\": seq, \"src\": id}")
        .integer("count", 10, 0, {}, "packets before end of stream")
        .number("rate", 0, 0, {}, "Hz; 0 = as fast as taken");
  }
  void configure(const Params& p) override {
    count_ = p.get<int64_t>("count");
    rate_ = p.get<double>("rate");
  }
  double period() const override { return rate_ > 0 ? 1 / rate_ : 0; }
  void process(Context& ctx) override {
    if (n_ >= count_) return ctx.end_of_stream();
    ctx.out(kOut, JsonValue{{{"n", n_++}, {"src", id()}}});
  }

 private:
  int64_t count_ = 0, n_ = 0;
  double rate_ = 0;
};

class Live final : public Node {
 public:
  static constexpr Out<JsonValue> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("test.live", "Live source of numbered json packets.")
        .source(SourceKind::live)
        .output(kOut, "out", "{\"n\": seq, \"src\": id}")
        .number("period", 0.1, 0, {}, "seconds between frames");
  }
  void configure(const Params& p) override { period_ = p.get<double>("period"); }
  double period() const override { return period_; }
  void process(Context& ctx) override { ctx.out(kOut, JsonValue{{{"n", n_++}, {"src", id()}}}); }

 private:
  int64_t n_ = 0;
  double period_ = 0.1;
};

class Pass final : public Node {
 public:
  static constexpr In<AnyPacket> kIn{0};
  static constexpr Out<AnyPacket> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("test.pass", "Forwards its input.")
        .input(kIn, "in", InputMode::trigger, "anything")
        .output(kOut, "out", "the same packet");
  }
  void process(Context& ctx) override { ctx.forward(kOut.index, ctx.packet(kIn.index)); }
};

json n_of(const JsonValue* v) { return v ? v->value.value("n", json()) : json(); }

class Add final : public Node {
 public:
  static constexpr In<JsonValue> kA{0};
  static constexpr In<JsonValue> kB{1};
  static constexpr In<JsonValue> kBias{2};
  static constexpr Out<JsonValue> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("test.add", "Combines two trigger inputs and a latest input.")
        .input(kA, "a", InputMode::trigger, "json with n")
        .input(kB, "b", InputMode::trigger, "json with n", true)
        .input(kBias, "bias", InputMode::latest, "json with n, sample-and-hold")
        .output(kOut, "out", "{\"a\", \"b\", \"bias\"}");
  }
  void process(Context& ctx) override {
    ctx.out(kOut, JsonValue{{{"a", n_of(ctx.in(kA))}, {"b", n_of(ctx.in(kB))}, {"bias", n_of(ctx.in(kBias))}}});
  }
};

class Block final : public Node {
 public:
  static constexpr In<AnyPacket> kIn{0};
  static constexpr Out<AnyPacket> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("test.block", "Waits for a TestGate pass, then forwards.")
        .input(kIn, "in", InputMode::trigger, "anything")
        .output(kOut, "out", "the same packet")
        .text("gate", "gate", "TestGate name")
        .number("timeout", 60, 0, {}, "seconds before the node fails");
  }
  void configure(const Params& p) override {
    gate_ = p.get<std::string>("gate");
    timeout_ = p.get<double>("timeout");
  }
  void process(Context& ctx) override {
    if (!TestGate::get(gate_).pass(timeout_)) throw std::runtime_error("test.block: gate " + gate_ + " timed out");
    ctx.forward(kOut.index, ctx.packet(kIn.index));
  }

 private:
  std::string gate_;
  double timeout_ = 60;
};

class Meet final : public Node {
 public:
  static constexpr In<AnyPacket> kIn{0};
  static constexpr Out<AnyPacket> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("test.meet", "Waits inside process() until its partner is inside process() too.")
        .input(kIn, "in", InputMode::trigger, "anything")
        .output(kOut, "out", "the same packet")
        .text("partner", "", "node id of the partner")
        .number("timeout", 30, 0, {}, "seconds before the node fails");
  }
  void configure(const Params& p) override {
    partner_ = p.get<std::string>("partner");
    timeout_ = p.get<double>("timeout");
  }
  void process(Context& ctx) override {
    if (!Rendezvous::get().meet(id(), partner_, timeout_))
      throw std::runtime_error("test.meet: " + partner_ + " never ran at the same time as " + id());
    ctx.forward(kOut.index, ctx.packet(kIn.index));
  }

 private:
  std::string partner_;
  double timeout_ = 30;
};

class Fail final : public Node {
 public:
  static constexpr In<AnyPacket> kIn{0};
  static constexpr Out<AnyPacket> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("test.fail", "Forwards, but throws on every `every`-th call.")
        .input(kIn, "in", InputMode::trigger, "anything")
        .output(kOut, "out", "the same packet")
        .integer("every", 10, 1, {}, "throw on calls every, 2·every, ...");
  }
  void configure(const Params& p) override { every_ = p.get<int64_t>("every"); }
  void process(Context& ctx) override {
    if (++calls_ % every_ == 0) throw std::runtime_error("planned failure " + std::to_string(calls_ / every_));
    ctx.forward(kOut.index, ctx.packet(kIn.index));
  }

 private:
  int64_t every_ = 10, calls_ = 0;
};

class Collect final : public Node {
 public:
  static constexpr In<AnyPacket> kIn{0};
  static NodeSpec spec() {
    return SpecBuilder("test.collect", "Keeps every packet it receives for the test to read.")
        .input(kIn, "in", InputMode::trigger, "anything", true)
        .text("name", "", "collector key; default: the node id");
  }
  void configure(const Params& p) override { name_ = p.get<std::string>("name"); }
  void process(Context& ctx) override {
    Collector::get().add(name_.empty() ? id() : name_, ctx.packet(kIn.index));
  }

 private:
  std::string name_;
};

// The generation-stamp oracle of DESIGN §6: appends [id, generation] to the packet's trail, where
// the generation is the node's configuration (its parameters), so a sink can check that every
// node that touched a packet ran under the configuration of the packet's epoch.
class Stamp final : public Node {
 public:
  static constexpr In<JsonValue> kIn{0};
  static constexpr Out<JsonValue> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("test.stamp", "Appends [id, generation] to the packet's trail.")
        .input(kIn, "in", InputMode::trigger, "json from test.counter or another test.stamp")
        .output(kOut, "out", "the input with this node's stamp appended to \"trail\"")
        .text("tag", "", "any text; dynamic (update keeps the instance)", true)
        .integer("k", 0, {}, {}, "any number; not dynamic (a change replaces the instance)");
  }
  static std::string generation(const json& params) { return params.value("tag", "") + "/" + std::to_string(params.value("k", 0)); }
  void configure(const Params& p) override { gen_ = generation(p.all()); }
  void update(const Params& p) override { gen_ = generation(p.all()); }
  void process(Context& ctx) override {
    json v = ctx.in(kIn)->value;
    v["trail"].push_back(json::array({id(), gen_}));
    ctx.out(kOut, JsonValue{std::move(v)});
  }

 private:
  std::string gen_;
};

// Emits `event` when the packet numbered `at` passes (skill tests: a stand-in for object.found,
// goal.reached, ...), with the packet's n and the node's tag as payload; forwards every packet.
class Signal final : public Node {
 public:
  static constexpr In<JsonValue> kIn{0};
  static constexpr Out<JsonValue> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("test.signal", "Emits an event when a given packet passes.")
        .input(kIn, "in", InputMode::trigger, "json from test.counter")
        .output(kOut, "out", "the input")
        .text("event", "test.signal", "event name")
        .integer("at", 0, 0, {}, "the packet n that fires the event")
        .text("tag", "", "copied into the payload");
  }
  void configure(const Params& p) override {
    event_ = p.get<std::string>("event");
    at_ = p.get<int64_t>("at");
    tag_ = p.get<std::string>("tag");
  }
  void process(Context& ctx) override {
    const JsonValue* v = ctx.in(kIn);
    if (v->value.value("n", int64_t{-1}) == at_) ctx.emit(event_, {{"n", at_}, {"tag", tag_}});
    ctx.out(kOut, *v);
  }

 private:
  std::string event_, tag_;
  int64_t at_ = 0;
};

// configure() waits for a pass of the TestGate named by `latch` (prepare off the hot path).
class Latch final : public Node {
 public:
  static constexpr In<AnyPacket> kIn{0};
  static constexpr Out<AnyPacket> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("test.latch", "Forwards; configure() waits for a TestGate pass.")
        .input(kIn, "in", InputMode::trigger, "anything")
        .output(kOut, "out", "the same packet")
        .text("latch", "latch", "TestGate name configure() waits on")
        .number("timeout", 60, 0, {}, "seconds before configure fails");
  }
  void configure(const Params& p) override {
    if (!TestGate::get(p.get<std::string>("latch")).pass(p.get<double>("timeout")))
      throw ConfigError("test.latch: latch timed out");
  }
  void process(Context& ctx) override { ctx.forward(kOut.index, ctx.packet(kIn.index)); }
};

// configure() throws when `fail` is set; activate() throws when `fail_activate` is set.
class ConfigFail final : public Node {
 public:
  static constexpr In<AnyPacket> kIn{0};
  static constexpr Out<AnyPacket> kOut{0};
  static NodeSpec spec() {
    return SpecBuilder("test.configfail", "Forwards; fails to configure or activate on request.")
        .input(kIn, "in", InputMode::trigger, "anything")
        .output(kOut, "out", "the same packet")
        .flag("fail", true, "configure() throws")
        .flag("fail_activate", false, "activate() throws");
  }
  void configure(const Params& p) override {
    if (p.get<bool>("fail")) throw ConfigError("cannot open the model file (test)");
    fail_activate_ = p.get<bool>("fail_activate");
  }
  void activate() override {
    if (fail_activate_) throw std::runtime_error("device busy (test)");
  }
  void process(Context& ctx) override { ctx.forward(kOut.index, ctx.packet(kIn.index)); }

 private:
  bool fail_activate_ = false;
};

// An actuator with a command deadline of 0.25 s and "stop" as its safe action; logs what happens.
class Actuator final : public Node {
 public:
  static constexpr In<JsonValue> kCmd{0};
  static NodeSpec spec() {
    return SpecBuilder("test.actuator", "Logs commands and safe actions (command deadline 0.25 s).")
        .input(kCmd, "cmd", InputMode::trigger, "json command", true)
        .deadline(0.25, "stop")
        .resource("actuator:${device}")
        .text("device", "a", "resource name (two actuators may not share one)");
  }
  void process(Context& ctx) override {
    const JsonValue* c = ctx.in(kCmd);
    ActuatorLog::get().add(id() + (c ? " cmd " + c->value.value("n", json()).dump() : " none"));
  }
  void safe_action(std::string_view reason) override { ActuatorLog::get().add(id() + " safe " + std::string(reason)); }
};

// Live source of device commands: `values[i]` ([a, b]) on wave i, as a twist (v, w) or an
// absolute PTU command (pan, tilt), then silence — the way a behaviour that ended goes quiet.
class Command final : public Node {
 public:
  static constexpr Out<Twist> kTwist{0};
  static constexpr Out<PtuCmd> kPtu{1};
  static NodeSpec spec() {
    return SpecBuilder("test.command", "Scripted twist / PTU commands, one per wave, then silence.")
        .source(SourceKind::live)
        .output(kTwist, "twist", "values[i] as {v, w}")
        .output(kPtu, "ptu", "values[i] as an absolute {pan, tilt}")
        .param({"values", ParamType::any_json, json::array(), {}, {}, {}, "list of [a, b]"})
        .number("period", 0.05, 0.001, {}, "seconds between commands");
  }
  void configure(const Params& p) override {
    values_ = p.at("values");
    period_ = p.get<double>("period");
  }
  double period() const override { return period_; }
  void process(Context& ctx) override {
    if (i_ >= values_.size()) return;
    const json& v = values_[i_++];
    ctx.out(kTwist, Twist{v.at(0).get<double>(), v.at(1).get<double>()});
    ctx.out(kPtu, PtuCmd{PtuCmd::Mode::absolute, v.at(0).get<double>(), v.at(1).get<double>()});
  }

 private:
  json values_;
  size_t i_ = 0;
  double period_ = 0.05;
};

}  // namespace

ActuatorLog& ActuatorLog::get() {
  static ActuatorLog l;
  return l;
}
void ActuatorLog::add(std::string line) {
  std::lock_guard lock(mu_);
  lines_.push_back(std::move(line));
}
std::vector<std::string> ActuatorLog::lines() {
  std::lock_guard lock(mu_);
  return lines_;
}
void ActuatorLog::reset() {
  std::lock_guard lock(mu_);
  lines_.clear();
}

void register_test_nodes(Registry& r) {
  r.add<Stamp>();
  r.add<Signal>();
  r.add<Latch>();
  r.add<ConfigFail>();
  r.add<Actuator>();
  r.add<Command>();
  r.add<Counter>();
  r.add<Live>();
  r.add<Pass>();
  r.add<Add>();
  r.add<Block>();
  r.add<Meet>();
  r.add<Fail>();
  r.add<Collect>();
}

TestGate& TestGate::get(const std::string& name) {
  static std::mutex mu;
  static std::map<std::string, std::unique_ptr<TestGate>> gates;
  std::lock_guard lock(mu);
  auto& g = gates[name];
  if (!g) g = std::make_unique<TestGate>();
  return *g;
}
void TestGate::allow(int n) {
  {
    std::lock_guard lock(mu_);
    credits_ += n;
  }
  cv_.notify_all();
}
void TestGate::open() {
  {
    std::lock_guard lock(mu_);
    open_ = true;
  }
  cv_.notify_all();
}
void TestGate::reset() {
  std::lock_guard lock(mu_);
  credits_ = 0;
  open_ = false;
}
bool TestGate::pass(double timeout_s) {
  std::unique_lock lock(mu_);
  ++waiting_;
  cv_.notify_all();
  bool ok = cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return open_ || credits_ > 0; });
  --waiting_;
  if (ok && !open_) --credits_;
  return ok;
}
int TestGate::waiting() const {
  std::lock_guard lock(mu_);
  return waiting_;
}
void TestGate::wait_for_waiting(int n) {
  std::unique_lock lock(mu_);
  cv_.wait(lock, [&] { return waiting_ >= n; });
}

Rendezvous& Rendezvous::get() {
  static Rendezvous r;
  return r;
}
bool Rendezvous::meet(const std::string& me, const std::string& partner, double timeout_s) {
  std::unique_lock lock(mu_);
  int round = ++arrived_[me];
  cv_.notify_all();
  return cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [&] { return arrived_[partner] >= round; });
}
void Rendezvous::reset() {
  std::lock_guard lock(mu_);
  arrived_.clear();
}

Collector& Collector::get() {
  static Collector c;
  return c;
}
void Collector::add(const std::string& name, const Packet& p) {
  {
    std::lock_guard lock(mu_);
    seen_[name].push_back(p);
  }
  cv_.notify_all();
}
void Collector::wait_for(const std::string& name, size_t n) {
  std::unique_lock lock(mu_);
  cv_.wait(lock, [&] { return seen_[name].size() >= n; });
}
std::vector<Packet> Collector::packets(const std::string& name) {
  std::lock_guard lock(mu_);
  return seen_[name];
}
std::vector<int64_t> Collector::seqs(const std::string& name) {
  std::vector<int64_t> out;
  for (const auto& p : packets(name)) out.push_back(p.meta().seq);
  return out;
}
void Collector::reset() {
  std::lock_guard lock(mu_);
  seen_.clear();
}

}  // namespace fovea::testing
