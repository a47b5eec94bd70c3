#include "sequencer/skill_catalog.hpp"

#include <algorithm>
#include <fstream>
#include <regex>
#include <sstream>

#include "engine/graph.hpp"
#include "robot/json_reader.hpp"
#include "sequencer/term.hpp"

namespace fovea::seq {

namespace {

// Skill and argument names are task-net symbols; event names are dotted (DESIGN §7).
bool good_name(const std::string& s) { return std::regex_match(s, std::regex("[a-z][a-z0-9-]*")); }
bool good_event(const std::string& s) { return std::regex_match(s, std::regex("[a-z][a-z0-9_-]*(\\.[a-z][a-z0-9_-]*)+")); }

std::vector<std::string> names(const JsonReader& r, const json& obj, const std::string& ptr, const char* key,
                               bool (*valid)(const std::string&), const char* what) {
  std::vector<std::string> out;
  const json* v = r.field(obj, ptr, key, true);
  if (!v) return out;
  if (!v->is_array()) {
    r.error(ptr + "/" + key, "must be an array of strings");
    return out;
  }
  for (size_t i = 0; i < v->size(); ++i) {
    const std::string p = ptr + "/" + key + "/" + std::to_string(i);
    if (!(*v)[i].is_string() || !valid((*v)[i].get<std::string>())) {
      r.error(p, std::string("must be ") + what);
      continue;
    }
    const std::string s = (*v)[i].get<std::string>();
    if (std::find(out.begin(), out.end(), s) != out.end()) r.error(p, "\"" + s + "\" appears twice");
    out.push_back(s);
  }
  return out;
}

bool any_name(const std::string& s) { return !s.empty(); }
bool lifecycle(const std::string& s) { return s == "configure" || s == "activate" || s == "deactivate"; }
bool field_name(const std::string& s) { return std::regex_match(s, std::regex("[a-z][a-z0-9_]*")); }

SkillEvent read_event(const JsonReader& r, const json& e, const std::string& ptr) {
  SkillEvent ev;
  r.object(e, ptr, {"name", "from", "payload", "ends", "doc"});
  ev.name = r.string(e, ptr, "name", std::nullopt);
  if (!ev.name.empty() && !good_event(ev.name)) r.error(ptr + "/name", "\"" + ev.name + "\" is not an event name like object.reached");
  ev.payload = names(r, e, ptr, "payload", field_name, "a payload field name (lower case, digits, _)");
  const std::string ends = r.string(e, ptr, "ends", std::string("none"));
  if (ends == "success") ev.ends = SkillEvent::Ends::success;
  else if (ends == "failure") ev.ends = SkillEvent::Ends::failure;
  else if (ends != "none") r.error(ptr + "/ends", "must be \"success\", \"failure\" or \"none\", not \"" + ends + "\"");
  ev.from = r.string(e, ptr, "from", std::string());
  if (!ev.from.empty() && !good_event(ev.from))
    r.error(ptr + "/from", "\"" + ev.from + "\" is not a node event name like object.found");
  ev.doc = r.string(e, ptr, "doc", std::string());
  return ev;
}

}  // namespace

const SkillEvent* SkillDecl::event(const std::string& n) const {
  for (const SkillEvent& e : events)
    if (e.name == n) return &e;
  return nullptr;
}

void SkillCatalog::add(SkillDecl decl) {
  std::string key = decl.name;
  skills_[key] = std::move(decl);
}

const SkillDecl* SkillCatalog::find(const std::string& name) const {
  auto it = skills_.find(name);
  return it == skills_.end() ? nullptr : &it->second;
}

std::vector<const SkillDecl*> SkillCatalog::declaring(const std::string& event) const {
  std::vector<const SkillDecl*> out;
  for (const auto& [name, s] : skills_)
    if (s.event(event)) out.push_back(&s);
  return out;
}

std::optional<SkillDecl> SkillCatalog::parse(const std::string& text, const std::string& file, Diagnostics& errors) {
  json j;
  std::vector<JsonError> json_errors;
  if (!parse_json_strict(text, j, json_errors)) {
    for (const auto& e : json_errors) errors.push_back({file, e.pointer, e.message, e.line, e.column});
    return std::nullopt;
  }
  const size_t before = errors.size();
  JsonReader r(file, errors);
  SkillDecl d;
  d.file = file;
  if (!r.object(j, "", {"format", "name", "server", "doc", "behaviour", "command", "arguments", "commands", "events",
                        "result", "completes", "resources", "stand_in"}))
    return std::nullopt;
  r.integer(j, "", "format", std::nullopt, 1, 1);
  d.name = r.string(j, "", "name", std::nullopt);
  if (!d.name.empty() && !good_name(d.name)) r.error("/name", "\"" + d.name + "\" is not a skill name (lower case, digits, -)");
  d.server = r.string(j, "", "server", std::nullopt);
  d.doc = r.string(j, "", "doc", std::nullopt);
  d.behaviour = r.string(j, "", "behaviour", std::string());
  d.arguments = names(r, j, "", "arguments", good_name, "an argument name (lower case, digits, -)");
  d.commands = names(r, j, "", "commands", lifecycle, "configure, activate or deactivate");
  if (!j.contains("commands")) d.commands = {"configure", "activate", "deactivate"};
  d.resources = names(r, j, "", "resources", any_name, "a resource name");
  d.stand_in = r.string(j, "", "stand_in", std::string());
  const std::string completes = r.string(j, "", "completes", std::string("on-event"));
  if (completes == "at-once") d.at_once = true;
  else if (completes != "on-event") r.error("/completes", "must be \"on-event\" or \"at-once\", not \"" + completes + "\"");

  if (const json* c = r.field(j, "", "command", true)) {
    if (!c->is_string()) r.error("/command", "must be a string holding an S-expression, e.g. \"(search ?objects)\"");
    else {
      try {
        d.command = read_one(c->get<std::string>(), file + "#/command");
        if (auto v = unbound_variable(*d.command, [&] {
              Bindings b;
              for (const std::string& a : d.arguments) b["?" + a] = SExpr{};
              return b;
            }()))
          r.error("/command", "uses " + *v + ", which is not one of the arguments");
      } catch (const SyntaxError& e) {
        r.error("/command", e.what());
      }
    }
  }
  if (const json* evs = r.field(j, "", "events", false)) {
    if (!evs->is_array()) r.error("/events", "must be an array of event declarations");
    else
      for (size_t i = 0; i < evs->size(); ++i) {
        const std::string ptr = "/events/" + std::to_string(i);
        SkillEvent ev = read_event(r, (*evs)[i], ptr);
        if (!ev.name.empty() && d.event(ev.name)) r.error(ptr + "/name", "event \"" + ev.name + "\" is declared twice");
        d.events.push_back(std::move(ev));
      }
  }
  const bool ends = std::any_of(d.events.begin(), d.events.end(), [](const SkillEvent& e) { return e.ends == SkillEvent::Ends::success; });
  if (!d.at_once && !ends && r.field(j, "", "events", true))
    r.error("/events", "an on-event skill needs at least one event with \"ends\": \"success\"");
  if (const json* res = r.field(j, "", "result", true)) {
    if (r.object(*res, "/result", {"event", "field", "take"})) {
      SkillResult sr;
      sr.event = r.string(*res, "/result", "event", std::nullopt);
      sr.field = r.string(*res, "/result", "field", std::nullopt);
      const std::string take = r.string(*res, "/result", "take", std::string("all"));
      if (take == "first") sr.first = true;
      else if (take != "all") r.error("/result/take", "must be \"all\" or \"first\", not \"" + take + "\"");
      const SkillEvent* ev = d.event(sr.event);
      if (!sr.event.empty() && (!ev || ev->ends != SkillEvent::Ends::success))
        r.error("/result/event", "\"" + sr.event + "\" is not one of this skill's success events");
      else if (ev && std::find(ev->payload.begin(), ev->payload.end(), sr.field) == ev->payload.end())
        r.error("/result/field", "\"" + sr.field + "\" is not in the payload of " + sr.event);
      d.result = sr;
    }
  }
  if (errors.size() != before) return std::nullopt;
  return d;
}

std::optional<SkillDecl> SkillCatalog::load_file(const std::filesystem::path& file, Diagnostics& errors) {
  std::ifstream in(file, std::ios::binary);
  if (!in) {
    errors.push_back({file.string(), "", "cannot open the file"});
    return std::nullopt;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  return parse(ss.str(), file.string(), errors);
}

SkillCatalog SkillCatalog::load_dir(const std::filesystem::path& root, Diagnostics& errors) {
  SkillCatalog catalog;
  std::error_code ec;
  if (!std::filesystem::is_directory(root, ec)) {
    errors.push_back({root.string(), "", "is not a directory of skill declarations"});
    return catalog;
  }
  std::vector<std::filesystem::path> files;
  for (const auto& server : std::filesystem::directory_iterator(root))
    if (server.is_directory())
      for (const auto& f : std::filesystem::directory_iterator(server.path()))
        if (f.path().extension() == ".json") files.push_back(f.path());
  std::sort(files.begin(), files.end());
  for (const auto& f : files) {
    std::optional<SkillDecl> d = load_file(f, errors);
    if (!d) continue;
    const std::string folder = f.parent_path().filename().string();
    if (d->server != folder) {
      errors.push_back({f.string(), "/server", "is \"" + d->server + "\" but the file is in skills/" + folder + "/"});
      continue;
    }
    if (const SkillDecl* other = catalog.find(d->name)) {
      errors.push_back({f.string(), "/name", "skill \"" + d->name + "\" is already declared in " + other->file});
      continue;
    }
    catalog.add(std::move(*d));
  }
  return catalog;
}

}  // namespace fovea::seq
