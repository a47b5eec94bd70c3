#include "sequencer/skill_bridge.hpp"

#include <spdlog/spdlog.h>

#include "sequencer/kb_objects.hpp"
#include "sequencer/term.hpp"

namespace fovea::seq {

namespace fs = std::filesystem;

skills::SkillBinding binding_of(const SkillDecl& decl, const fs::path& root) {
  skills::SkillBinding b;
  b.name = decl.name;
  b.behaviour = root / decl.behaviour;
  b.args = decl.arguments;
  for (const auto& e : decl.events) {
    skills::EventRule r;
    r.on = e.from.empty() ? e.name : e.from;
    r.emit = e.name;
    r.then = e.ends == SkillEvent::Ends::success   ? skills::EventRule::Then::succeed
             : e.ends == SkillEvent::Ends::failure ? skills::EventRule::Then::fail
                                                   : skills::EventRule::Then::keep;
    b.events.push_back(std::move(r));
  }
  return b;
}

json skill_argument(const SExpr& arg) {
  if (!arg.is_list()) return term_to_json(arg);
  bool pairs = !arg.items.empty();
  for (const auto& i : arg.items) pairs = pairs && i.is_list() && i.size() == 2 && i[0].is_symbol();
  if (pairs) {
    json o = json::object();
    for (const auto& i : arg.items) o[i[0].text] = skill_argument(i[1]);
    return o;
  }
  json a = json::array();
  for (const auto& i : arg.items) a.push_back(skill_argument(i));
  return a;
}

SkillBridge::SkillBridge(Runtime& runtime, skills::SkillServer& server, const SkillCatalog& catalog, KnowledgeBase* kb,
                         const fs::path& root)
    : rt_(runtime), server_(server), catalog_(catalog), kb_(kb) {
  for (const auto& [name, decl] : catalog.all())
    if (!decl.behaviour.empty()) server_.declare(binding_of(decl, root));
  subscription_ = rt_.bus().subscribe({"kb.assert", "kb.retract", kSpeechHeard}, {}, [this](const Event& e) {
    std::lock_guard lock(mu_);
    kb_events_.push_back(e);
  });
}

SkillBridge::~SkillBridge() { rt_.bus().unsubscribe(subscription_); }

std::vector<AgendaEvent> SkillBridge::execute(const std::vector<AgendaCommand>& commands) {
  std::vector<AgendaEvent> answers;
  for (const auto& c : commands) {
    if (c.kind == AgendaCommand::Kind::activate) {
      const SkillDecl* decl = catalog_.find(c.skill);
      if (decl && decl->at_once && decl->behaviour.empty()) continue;
      json args = json::array();
      for (const auto& a : c.args) args.push_back(skill_argument(a));
      skills::SkillResult r = server_.activate(c.skill, args);
      if (!r.ok) {
        answers.push_back({"skill.failed", {{"reason", r.message}}, c.skill, c.call});
        continue;
      }
      activation_of_[c.call] = r.activation;
      call_of_[r.activation] = c.call;
    } else {
      auto it = activation_of_.find(c.call);
      if (it == activation_of_.end()) continue;  // it ended (and left the graph) already
      // A deactivation the server cannot carry out (the transaction failed) leaves the skill
      // running: say so, the agenda has moved on either way.
      if (skills::SkillResult r = server_.deactivate(it->second); !r.ok)
        spdlog::error("deactivate call={} {}: {}", c.call, c.skill, r.message);
      call_of_.erase(it->second);
      activation_of_.erase(it);
    }
  }
  return answers;
}

std::vector<AgendaEvent> SkillBridge::take_events() {
  std::vector<Event> kb;
  {
    std::lock_guard lock(mu_);
    kb.swap(kb_events_);
  }
  std::vector<AgendaEvent> out;
  for (const auto& e : kb) {
    if (e.name == kSpeechHeard) out.push_back({e.name, e.payload, "", 0});  // a spoken order, maybe
    else if (kb_) apply_object_event(*kb_, e.name, e.payload);
  }
  for (const auto& e : server_.take_events()) {
    auto it = call_of_.find(e.activation);
    // Not an activation of ours (`fovea serve`'s skill.activate shares the server): the agenda
    // must not take its events for those of a call of the same skill.
    if (it == call_of_.end()) continue;
    if (e.name == kSpeechHeard && e.end == skills::SkillEvent::End::none) continue;  // passed on above, once
    const int call = it->second;
    out.push_back({e.name, e.payload, e.skill, call});
    if (e.end != skills::SkillEvent::End::none) {
      activation_of_.erase(call);
      call_of_.erase(it);
    }
  }
  if (skills::SkillResult r = server_.settle(); !r.ok) spdlog::error("settling the ended skills: {}", r.message);
  return out;
}

}  // namespace fovea::seq
