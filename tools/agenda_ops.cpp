#include "tools/agenda_ops.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <condition_variable>
#include <cstdint>

#include "engine/runtime.hpp"
#include "sequencer/orders.hpp"
#include "sequencer/spoken_orders.hpp"
#include "tools/skill_ops.hpp"

namespace fovea::cli {

using control::Args;
using control::Code;
using control::ControlError;
using control::Session;

AgendaService::AgendaService(Runtime& runtime, skills::SkillServer& server, const seq::SkillCatalog& catalog,
                             const std::vector<std::string>& tasknets, const std::filesystem::path& root, double period)
    : rt_(runtime), bridge_(runtime, server, catalog, &kb, root), period_(period) {
  for (const std::string& f : tasknets) raps.load_file(f, catalog);
  agenda = std::make_unique<seq::Agenda>(raps, catalog, kb);
}

AgendaService::~AgendaService() {
  stepper_.request_stop();
  if (stepper_.joinable()) stepper_.join();
}

void AgendaService::step_held() {
  std::vector<seq::AgendaEvent> events = std::exchange(refused_, {});
  std::vector<seq::AgendaEvent> from_skills = bridge_.take_events();
  events.insert(events.end(), from_skills.begin(), from_skills.end());
  for (const seq::SpokenOrder& o : seq::add_spoken_orders(*agenda, events)) {  // listed like agenda.order's
    if (o.task) entries[o.task] = o.entry;
    if (o.answer) entries[o.answer] = o.answer_entry;
  }
  refused_ = bridge_.execute(agenda->step(rt_.clock().now(), events));
}

void AgendaService::step() {
  std::lock_guard lock(mu);
  step_held();
}

void AgendaService::start() {
  stepper_ = std::jthread([this](std::stop_token stop) {
    std::mutex m;
    std::condition_variable_any cv;
    while (!stop.stop_requested()) {
      try {
        step();
      } catch (const std::exception& e) {  // a failed step must not take the server down
        spdlog::error("agenda step: {}", e.what());
      }
      std::unique_lock lock(m);
      cv.wait_for(lock, stop, std::chrono::duration<double>(period_), [] { return false; });
    }
  });
}

namespace {

json entry_json(const seq::Agenda& a, int id, const std::string& entry) {
  json j = {{"task", id}, {"entry", entry}, {"state", seq::state_name(a.state(id))}};
  if (!a.reason(id).empty()) j["reason"] = a.reason(id);
  return j;
}

int task_arg(const Args& a, const AgendaService& s) {
  if (!a.has("task"))
    throw ControlError(Code::bad_request, "\"task\" is required: the number agenda.order returned", "/args/task");
  const int id = static_cast<int>(a.integer("task", 0, 1, INT32_MAX));
  if (!s.entries.count(id))
    throw ControlError(Code::not_found,
                       "task " + std::to_string(id) + " is not an agenda entry (agenda.list lists them)", "/args/task");
  return id;
}

}  // namespace

void add_agenda_ops(control::ControlServer& server, AgendaService& s) {
  server.add_op("agenda.order", [&s](const Args& a, Session&) {
    a.only({"text", "entry"});
    if (a.has("text") == a.has("entry"))
      throw ControlError(Code::bad_request,
                         "give \"text\" (an order, e.g. \"follow me\") or \"entry\" (a call, e.g. \"(follow-me)\")",
                         "/args");
    seq::SExpr entry;
    try {
      entry = a.has("text") ? seq::parse_order(a.string("text")).entry : seq::read_one(a.string("entry"), "entry");
    } catch (const seq::OrderError& e) {
      throw ControlError(Code::bad_request, e.what(), "/args/text");
    } catch (const seq::SyntaxError& e) {
      throw ControlError(Code::bad_request, e.what(), "/args/entry");
    }
    std::lock_guard lock(s.mu);
    int id = 0;
    try {
      id = s.agenda->add(entry);
    } catch (const seq::SyntaxError& e) {
      throw ControlError(Code::bad_request, e.message(), a.has("text") ? "/args/text" : "/args/entry");
    }
    s.entries[id] = entry.str();
    s.step_held();
    return entry_json(*s.agenda, id, entry.str());
  });
  server.add_op("agenda.list", [&s](const Args& a, Session&) {
    a.only({});
    std::lock_guard lock(s.mu);
    s.step_held();  // what has happened since (skill events, spoken orders) is in the list
    json out = json::array();
    for (const auto& [id, entry] : s.entries) out.push_back(entry_json(*s.agenda, id, entry));
    return out;
  });
  server.add_op("agenda.cancel", [&s](const Args& a, Session&) {
    a.only({"task"});
    std::lock_guard lock(s.mu);
    const int id = task_arg(a, s);
    s.agenda->cancel(id);
    s.step_held();
    return entry_json(*s.agenda, id, s.entries.at(id));
  });
  server.add_op("agenda.trace", [&s](const Args& a, Session&) {
    a.only({"task"});
    std::lock_guard lock(s.mu);
    s.step_held();
    json out = json::array();
    const int task = a.has("task") ? task_arg(a, s) : 0;
    for (const seq::TraceEntry& e : s.agenda->trace().entries())
      if (!task || e.task == task) out.push_back(e.str());
    return out;
  });
}

ServeSequencer::ServeSequencer(control::ControlServer& server, Runtime& runtime, GraphSpec graph,
                               const std::filesystem::path& skills_dir, const std::vector<std::string>& tasknets) {
  Diagnostics errors;
  catalog_ = seq::SkillCatalog::load_dir(skills_dir, errors);
  if (!errors.empty()) throw std::runtime_error(format(errors.front()));
  skills_ = std::make_unique<skills::SkillServer>(runtime, std::move(graph));
  // The repository is the skills folder's parent ("skills/" and "skills" alike).
  std::filesystem::path skills_abs = std::filesystem::absolute(skills_dir).lexically_normal();
  if (!skills_abs.has_filename()) skills_abs = skills_abs.parent_path();
  const std::filesystem::path root = skills_abs.parent_path();
  add_skill_ops(server, *skills_, catalog_);
  if (tasknets.empty()) {  // with task nets the agenda's skill bridge declares them
    for (const auto& [name, decl] : catalog_.all())
      if (!decl.behaviour.empty()) skills_->declare(seq::binding_of(decl, root));
    return;
  }
  try {
    agenda_ = std::make_unique<AgendaService>(runtime, *skills_, catalog_, tasknets, root);
  } catch (const seq::SyntaxError& e) {
    throw std::runtime_error(e.what());
  }
  add_agenda_ops(server, *agenda_);
}

ServeSequencer::~ServeSequencer() {
  agenda_.reset();  // the stepper first: it activates skills
  skills_.reset();
}

void ServeSequencer::start() {
  if (agenda_) agenda_->start();  // its steps settle ended skills
  else skills_->start_settler();  // skill.* alone: ended skills still leave the graph
}

}  // namespace fovea::cli
