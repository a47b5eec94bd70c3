// Fuzz target for the task-net loader and the agenda interpreter (sequencer/tasknet.hpp,
// sequencer/agenda.hpp, DESIGN §12): any text either loads or gives a SyntaxError with a place;
// every RAP that loads and takes no arguments is run for a few steps with skill events, and the
// interpreter never throws, never loops without end, and deactivates what it activated.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <map>
#include <string>
#include <string_view>

#include "sequencer/agenda.hpp"

namespace {

using namespace fovea::seq;

// Two on-event skills with a result and an at-once one, declared in code (no files in a fuzzer).
const SkillCatalog& skills() {
  static const SkillCatalog c = [] {
    SkillCatalog out;
    for (const char* name : {"a", "b"}) {
      SkillDecl d;
      d.name = name;
      d.server = "fuzz";
      d.arguments = {"x"};
      d.events = {{std::string(name) + ".done", {"value"}, SkillEvent::Ends::success, ""},
                  {std::string(name) + ".failed", {"reason"}, SkillEvent::Ends::failure, ""},
                  {std::string(name) + ".note", {"value", "more"}, SkillEvent::Ends::none, ""}};
      d.result = SkillResult{std::string(name) + ".done", "value", false};
      out.add(d);
    }
    SkillDecl say;
    say.name = "say";
    say.server = "fuzz";
    say.arguments = {"text"};
    say.at_once = true;
    out.add(say);
    return out;
  }();
  return c;
}

// Answers every plan with the steps (a 1) (b 2), or unsolvable for goals starting with `no`.
class FuzzPlanner : public PlannerService {
 public:
  PlanTicket start(const SExpr& goal, const KbSnapshot&, double) override {
    jobs_[++next_] = goal.head() != "no";
    return next_;
  }
  std::optional<PlanResult> poll(PlanTicket t) override {
    auto it = jobs_.find(t);
    if (it == jobs_.end()) return std::nullopt;
    PlanResult r;
    if (it->second) r.steps = {read_one("(a 1)"), read_one("(b 2)")};
    else r.status = PlanResult::Status::unsolvable;
    jobs_.erase(it);
    return r;
  }
  void cancel(PlanTicket t) override { jobs_.erase(t); }

 private:
  std::map<PlanTicket, bool> jobs_;
  PlanTicket next_ = 0;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  TaskNetLibrary lib;
  try {
    lib.load_text(text, "fuzz.rap", skills());
  } catch (const SyntaxError& e) {
    if (e.where().line < 1 || e.where().column < 1) std::abort();
    return 0;
  }
  KnowledgeBase kb;
  kb.tell(read_one("(ready yes)"));
  FuzzPlanner planner;
  Agenda agenda(lib, skills(), kb, &planner);
  for (const RapDef& r : lib.raps())
    if (r.params.empty()) agenda.add(list({symbol(r.name)}));
  // Events picked by the input's bytes, so the fuzzer steers which branches end how.
  const AgendaEvent events[] = {{"a.done", {{"value", 1}}, "", 0},
                                {"b.failed", {{"reason", "x"}}, "", 0},
                                {"a.note", {{"value", "v"}, {"more", 2}}, "", 0},
                                {"b.done", {{"value", {1, 2}}}, "", 0},
                                {"a.failed", {{"reason", "y"}}, "", 0}};
  std::map<int, int> active;  // call → +1 per activate, −1 per deactivate
  for (int tick = 0; tick < 24; ++tick) {
    const AgendaEvent& e = events[size ? static_cast<uint8_t>(text[static_cast<size_t>(tick) % size]) % 5 : 0];
    for (const AgendaCommand& c : agenda.step(tick * 0.5, {e})) {
      if (c.skill == "say") continue;
      active[c.call] += c.kind == AgendaCommand::Kind::activate ? 1 : -1;
      if (active[c.call] < 0 || active[c.call] > 1) std::abort();
    }
  }
  if (agenda.trace().entries().size() > 1'000'000) std::abort();
  return 0;
}
