#pragma once
// Shared pieces of the sequencer tests: test skills declared in code, the repository's skill
// declarations, event builders, a scripted planner, and golden-file comparison.

#include <gtest/gtest.h>

#include <deque>
#include <fstream>
#include <initializer_list>
#include <map>
#include <sstream>
#include <string>

#include "sequencer/agenda.hpp"
#include "sequencer/planner_service.hpp"
#include "sequencer/skill_catalog.hpp"

namespace fovea::seq::test {

// DESIGN §10, the paper's figure 19, verbatim.
inline constexpr const char* kFigure19 =
    "(define-rap (goto-object ?objectid) (method (context (object ?type ?objectid ?color ?d))\n"
    "(task-net (sequence (t1 (follow-object ?objectid)) (t2 (search-object ?type ?color => ?object))\n"
    "(t3 (move-to-object-blind ?object ?d))))))\n";

// Getting a box out of a stack with (plan ...) (issue 8, done-when 4): the scripted-planner and
// the real-planner tests run the same task nets over the same blocks-world facts.
inline constexpr const char* kBoxesRap = R"(
  (define-rap (fetch-box ?box)
    (method (context (box ?box))
      (task-net (sequence (get (plan (holding ?box) :time-limit 5))
                          (say "I have the box")))))
  ; the stand-in manipulation skills keep the blocks-world facts up to date
  (define-rap (unstack-box ?x ?y)
    (method (task-net (sequence (unstack ?x ?y) (retract (on ?x ?y)) (tell (holding ?x)))))))";
// A stack c on b on a: the box to fetch is at the bottom, so the planner must clear it first.
inline constexpr std::initializer_list<const char*> kStackFacts = {
    "(box a)", "(box b)", "(box c)", "(on c b)", "(on b a)", "(ontable a)", "(clear c)", "(handempty)"};

// What fetching box a gives the skills: the five-step plan, then say.
inline constexpr const char* kBoxFromStackCommands =
    "activate call=1 (unstack c b)\n"
    "deactivate call=1 unstack\nactivate call=2 (put-down c)\n"
    "deactivate call=2 put-down\nactivate call=3 (unstack b a)\n"
    "deactivate call=3 unstack\nactivate call=4 (put-down b)\n"
    "deactivate call=4 put-down\nactivate call=5 (pick-up a)\n"
    "deactivate call=5 pick-up\nactivate call=6 (say \"I have the box\")\n"
    "deactivate call=6 say\n";

// A skill `name` with `args` arguments, ending with `<name>.done` (payload: value) or
// `<name>.failed` (payload: reason); its result is the `value` of the done event.
inline SkillDecl test_skill(const std::string& name, size_t args, bool with_result = false) {
  SkillDecl d;
  d.name = name;
  d.server = "test";
  d.doc = "test skill";
  for (size_t i = 0; i < args; ++i) d.arguments.push_back("a" + std::to_string(i + 1));
  d.events.push_back({name + ".done", {"value"}, SkillEvent::Ends::success, "", ""});
  d.events.push_back({name + ".failed", {"reason"}, SkillEvent::Ends::failure, "", ""});
  d.events.push_back({name + ".note", {"value"}, SkillEvent::Ends::none, "", ""});
  if (with_result) d.result = SkillResult{name + ".done", "value", false};
  d.file = "<test>";
  return d;
}

// The declarations in skills/ (figure 19's primitives, say, the manipulation stand-ins).
inline const SkillCatalog& repository_skills() {
  static const SkillCatalog catalog = [] {
    Diagnostics errors;
    SkillCatalog c = SkillCatalog::load_dir(FOVEA_SOURCE_DIR "/skills", errors);
    for (const Diagnostic& d : errors) ADD_FAILURE() << format(d);
    return c;
  }();
  return catalog;
}

inline AgendaEvent done(const std::string& skill, json value = nullptr) {
  return {skill + ".done", {{"value", value}}, "", 0};
}
inline AgendaEvent failed(const std::string& skill, const std::string& reason) {
  return {skill + ".failed", {{"reason", reason}}, "", 0};
}

inline std::string commands_text(const std::vector<AgendaCommand>& cs) {
  std::string out;
  for (const AgendaCommand& c : cs) out += c.str() + "\n";
  return out;
}

// Plans scripted per goal text; a result appears after `delay_polls` polls.
class ScriptedPlanner : public PlannerService {
 public:
  struct Script {
    PlanResult result;
    int delay_polls = 0;
  };
  std::map<std::string, Script> scripts;  // goal.str() → result
  std::vector<std::string> log;           // start/poll/cancel calls, for asserting the protocol
  KbSnapshot last_snapshot;

  PlanTicket start(const SExpr& goal, const KbSnapshot& snapshot, double time_limit_s) override {
    const PlanTicket t = next_++;
    log.push_back("start " + std::to_string(t) + " " + goal.str() + " limit " +
                  std::to_string(static_cast<int>(time_limit_s)));
    last_snapshot = snapshot;
    auto it = scripts.find(goal.str());
    jobs_[t] = it == scripts.end() ? Script{{PlanResult::Status::unsupported, {}, "no script for " + goal.str()}, 0}
                                   : it->second;
    return t;
  }
  std::optional<PlanResult> poll(PlanTicket t) override {
    auto it = jobs_.find(t);
    if (it == jobs_.end()) return std::nullopt;
    if (it->second.delay_polls-- > 0) return std::nullopt;
    PlanResult r = it->second.result;
    jobs_.erase(it);
    log.push_back("result " + std::to_string(t) + " " + status_name(r.status));
    return r;
  }
  void cancel(PlanTicket t) override {
    if (jobs_.erase(t)) log.push_back("cancel " + std::to_string(t));
  }

 private:
  std::map<PlanTicket, Script> jobs_;
  PlanTicket next_ = 1;
};

// Compares `text` with tests/data/sequencer/<name>; FOVEA_UPDATE_GOLDEN=1 rewrites the file.
inline void expect_golden(const std::string& name, const std::string& text) {
  const std::string path = FOVEA_SOURCE_DIR "/tests/data/sequencer/" + name;
  if (const char* u = std::getenv("FOVEA_UPDATE_GOLDEN"); u && std::string(u) == "1") {
    std::ofstream(path, std::ios::binary) << text;
    return;
  }
  std::ifstream in(path, std::ios::binary);
  ASSERT_TRUE(in) << "missing golden file " << path << " (run with FOVEA_UPDATE_GOLDEN=1 to write it)";
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), text) << "golden " << path << " differs (FOVEA_UPDATE_GOLDEN=1 rewrites it after review)";
}

}  // namespace fovea::seq::test
