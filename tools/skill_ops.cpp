#include "tools/skill_ops.hpp"

#include <algorithm>
#include <cstdint>

namespace fovea::cli {

using control::Args;
using control::Code;
using control::ControlError;
using control::Session;

namespace {

json declaration_json(const seq::SkillDecl& d) {
  json events = json::array();
  for (const auto& e : d.events) {
    const char* ends = e.ends == seq::SkillEvent::Ends::success   ? "success"
                       : e.ends == seq::SkillEvent::Ends::failure ? "failure"
                                                                  : "none";
    events.push_back({{"name", e.name}, {"payload", e.payload}, {"ends", ends}});
  }
  return {{"name", d.name}, {"server", d.server}, {"arguments", d.arguments}, {"events", events},
          {"behaviour", d.behaviour}, {"doc", d.doc}};
}

json result_json(const skills::SkillResult& r) {
  if (!r.ok) {
    ControlError e(r.tx.code == "conflict" ? Code::conflict
                   : r.tx.code.empty()     ? Code::bad_request
                                           : Code::invalid_graph,
                   r.message, "/args");
    if (!r.tx.errors.empty()) e.detail = {{"transaction", r.tx.to_json()}};
    throw e;
  }
  return {{"activation", r.activation}, {"epoch", r.tx.epoch}, {"diff", r.tx.diff}};
}

}  // namespace

void add_skill_ops(control::ControlServer& server, skills::SkillServer& skills, const seq::SkillCatalog& catalog) {
  server.add_op("skill.list", [&catalog](const Args& a, Session&) {
    a.only({});
    json out = json::array();
    for (const auto& [name, d] : catalog.all()) out.push_back(declaration_json(d));
    return out;
  });
  server.add_op("skill.activate", [&skills](const Args& a, Session&) {
    a.only({"skill", "args"});
    const std::string name = a.string("skill");
    if (!skills.find(name))
      throw ControlError(Code::not_found, "no skill \"" + name + "\" with a behaviour (skill.list lists them)",
                         "/args/skill");
    const json args = a.has("args") ? a.value("args") : json::array();
    if (!args.is_array() && !args.is_object())
      throw ControlError(Code::bad_request, "\"args\" must be an array (in order) or an object (by name)", "/args/args");
    return result_json(skills.activate(name, args));
  });
  server.add_op("skill.deactivate", [&skills](const Args& a, Session&) {
    a.only({"activation"});
    // integer() treats a key as optional: without this check a missing activation would be
    // reported as "activation -1 is not active".
    if (!a.has("activation"))
      throw ControlError(Code::bad_request, "\"activation\" is required: the number skill.activate returned",
                         "/args/activation");
    const auto id = static_cast<uint64_t>(a.integer("activation", 0, 1, INT64_MAX));
    const auto active = skills.active();
    if (std::find(active.begin(), active.end(), id) == active.end())
      throw ControlError(Code::not_found, "activation " + std::to_string(id) + " is not active", "/args/activation");
    json r = result_json(skills.deactivate(id));
    r.erase("activation");
    return r;
  });
  server.add_op("skill.active", [&skills](const Args& a, Session&) {
    a.only({});
    return json(skills.active());
  });
}

}  // namespace fovea::cli
