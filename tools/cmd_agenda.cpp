// `fovea agenda TASKNETS... --scenario SCENARIO [--order "..."]... [--entry "(...)"]... [--heard SCRIPT]`: the
// sequencer with the engine and the simulator (sequencer/agenda_session.hpp). The task nets are
// loaded against the skill declarations in ROOT/skills, the orders become agenda entries (spoken
// ones, from --heard, when the robot hears them; one that does not parse is answered aloud), and the
// robot's base behaviour runs the scenario on the virtual clock until every entry has ended or
// the time is up. Progress is the agenda's trace, one line per state change, command or event;
// a summary line per entry follows. Exit 0: every entry succeeded; 1: one did not (or the time
// ran out first); 2: bad input, named with file:line:col or the order's word.
#include <cstdio>
#include <iostream>

#include "sequencer/agenda_session.hpp"
#include "sequencer/orders.hpp"
#include "tools/cli.hpp"

namespace fovea::cli {

namespace {

struct AgendaArgs {
  std::vector<std::string> tasknets, orders, entries, behaviours;
  std::string scenario, domain, heard, root = ".";
  double until = 0;
  bool quiet = false;
};

int agenda(const AgendaArgs& a) {
  namespace fs = std::filesystem;
  using namespace fovea::seq;
  if (a.orders.empty() && a.entries.empty() && a.heard.empty()) {
    std::cerr << "fovea agenda: nothing to do: give --order \"...\", --entry \"(rap arg ...)\" or --heard SCRIPT\n";
    return kUsage;
  }
  if (!fs::is_directory(fs::path(a.root) / "skills")) {
    std::cerr << "fovea agenda: no skills/ under " << a.root << " (run it from the repository, or give --root DIR)\n";
    return kUsage;
  }
  std::vector<SExpr> calls;
  for (const std::string& text : a.orders) {
    try {
      calls.push_back(parse_order(text).entry);
    } catch (const OrderError& e) {
      std::cerr << "fovea agenda: --order \"" << text
                << "\": " << (e.word() ? "word " + std::to_string(e.word()) : std::string("at the end")) << ": "
                << e.what() << "\n";
      return kUsage;
    }
  }
  for (const std::string& text : a.entries) {
    try {
      calls.push_back(read_one(text, "--entry"));
    } catch (const SyntaxError& e) {
      std::cerr << "fovea agenda: " << e.what() << "\n";
      return kUsage;
    }
  }
  SessionOptions o;
  o.root = a.root;
  o.scenario = a.scenario;
  for (const std::string& t : a.tasknets) o.tasknets.emplace_back(t);
  o.domain = a.domain;
  o.heard = a.heard;
  for (const std::string& b : a.behaviours) {
    const size_t eq = b.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == b.size()) {
      std::cerr << "fovea agenda: --behaviour " << b << ": expected SKILL=FILE\n";
      return kUsage;
    }
    o.behaviours[b.substr(0, eq)] = fs::absolute(b.substr(eq + 1));
  }
  Diagnostics errors;
  std::unique_ptr<AgendaSession> session = AgendaSession::open(o, errors);
  for (const Diagnostic& d : errors) std::cerr << format(d) << "\n";
  if (!session) return kUsage;
  std::vector<std::pair<int, std::string>> ids;
  for (const SExpr& call : calls) {
    try {
      ids.emplace_back(session->agenda().add(call), call.str());
    } catch (const SyntaxError& e) {
      std::cerr << "fovea agenda: " << call.str() << ": " << e.message() << "\n";
      return kUsage;
    }
  }
  const double end = session->run(a.until, [&](const TraceEntry& e) {
    if (!a.quiet) std::cout << e.str() << "\n" << std::flush;
  });
  int code = kOk;
  for (const auto& [id, what] : ids) {
    const TaskState s = session->agenda().state(id);
    const std::string& why = session->agenda().reason(id);
    std::printf("; %s %s%s%s\n", what.c_str(), state_name(s), why.empty() ? "" : " -- ", why.c_str());
    if (s != TaskState::succeeded) code = kRuntimeFailure;
  }
  for (const SpokenOrder& heard : session->spoken()) {
    if (!heard.task) {
      std::printf("; heard \"%s\": not an order -- %s\n", heard.text.c_str(), heard.error.c_str());
      code = kRuntimeFailure;
      continue;
    }
    const TaskState s = session->agenda().state(heard.task);
    const std::string& why = session->agenda().reason(heard.task);
    std::printf("; heard \"%s\": %s %s%s%s\n", heard.text.c_str(), heard.entry.c_str(), state_name(s),
                why.empty() ? "" : " -- ", why.c_str());
    if (s != TaskState::succeeded) code = kRuntimeFailure;
  }
  std::printf("; stopped at %.3f s%s\n", end, session->agenda().idle() ? "" : " (time limit; entries still running)");
  return code;
}

}  // namespace

void add_agenda(CLI::App& app, GlobalOptions& /*g*/) {
  auto a = std::make_shared<AgendaArgs>();
  auto* cmd = app.add_subcommand("agenda", "run task nets with the engine and the simulator (docs/sequencer.md)");
  cmd->add_option("tasknets", a->tasknets, "task-net files (.rap) with define-rap forms")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--scenario", a->scenario, "simulator scenario (graphs/scenarios/*.json)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("--order", a->orders, "a text order, e.g. \"search red balls\" (repeatable)");
  cmd->add_option("--entry", a->entries, "an agenda entry as a call, e.g. \"(goto-object obj-1)\" (repeatable)");
  cmd->add_option(
         "--heard", a->heard,
         "what people say to the robot: \"seconds<TAB>sentence\" lines (speech.script); each is a spoken order")
      ->check(CLI::ExistingFile);
  cmd->add_option("--domain", a->domain, "PDDL domain for (plan ...) steps (without: a plan step fails)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--root", a->root, "repository root: skills/ and graphs/behaviours/robot.json")
      ->capture_default_str();
  cmd->add_option("--until", a->until, "stop at this virtual time in seconds (default: the scenario's duration)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--behaviour", a->behaviours, "SKILL=FILE: run SKILL with another behaviour file (repeatable)");
  cmd->add_flag("--quiet", a->quiet, "no trace lines, only the summary");
  cmd->footer(
      "Prints the agenda's trace as it runs, then one '; ENTRY STATE -- REASON' line per entry.\n"
      "Exit codes: 0 every entry succeeded, 1 one failed or the time ran out, 2 input error.");
  cmd->callback([a] { throw ExitWith{agenda(*a)}; });
}

}  // namespace fovea::cli
