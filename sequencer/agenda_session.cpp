// AgendaSession (see agenda_session.hpp): loading, and the boundary loop.
#include "sequencer/agenda_session.hpp"

#include <algorithm>
#include <optional>
#include <stdexcept>

#include "engine/graph.hpp"
#include "engine/runtime.hpp"
#include "hw/register.hpp"
#include "hw/sim/scenario.hpp"
#include "hw/sim/world_registry.hpp"
#include "hw/speech/speech_script.hpp"
#include "operators/register.hpp"
#include "sequencer/planner/strips_service.hpp"
#include "sequencer/skill_bridge.hpp"
#include "sequencer/spoken_orders.hpp"
#include "skills/skill_server.hpp"

namespace fovea::seq {

namespace fs = std::filesystem;

namespace {

// Adds the ears (a speech.script of `script`) to the base, into its hw.speech's heard input.
// Returns the number of sentences in the script, or nullopt with the problem in `errors`.
std::optional<size_t> add_ears(GraphSpec& base, const fs::path& script, Diagnostics& errors) {
  const auto speech =
      std::find_if(base.nodes.begin(), base.nodes.end(), [](const auto& n) { return n.second.type == "hw.speech"; });
  if (speech == base.nodes.end()) {
    errors.push_back({base.file, "/nodes", "no hw.speech node to hear the spoken orders of " + script.string()});
    return std::nullopt;
  }
  if (base.nodes.count("ears")) {
    errors.push_back({base.file, "/nodes/ears", "the base has a node \"ears\" already; the spoken orders need the id"});
    return std::nullopt;
  }
  std::vector<hw::SpeechScript::Line> lines;
  try {
    lines = hw::SpeechScript::load(script.string());
  } catch (const ConfigError& e) {
    errors.push_back({"", "", std::string("spoken orders: ") + e.what()});  // e names the file and line
    return std::nullopt;
  }
  NodeDecl ears;
  ears.id = "ears";
  ears.type = "speech.script";
  ears.params = {{"path", fs::absolute(script).string()}};
  ears.file = base.file;
  base.nodes.emplace(ears.id, std::move(ears));
  EdgeDecl e;
  e.from = {"ears", "text"};
  e.to = {speech->first, "heard"};
  e.file = base.file;
  base.edges.push_back(std::move(e));
  return lines.size();
}

}  // namespace

struct AgendaSession::Impl {
  Registry registry;
  std::string world;
  std::optional<sim::Scenario> scenario;
  SkillCatalog skills;
  TaskNetLibrary raps;
  KnowledgeBase kb;
  std::unique_ptr<planner::StripsPlannerService> planner;
  std::unique_ptr<Runtime> rt;
  std::unique_ptr<skills::SkillServer> server;
  std::unique_ptr<SkillBridge> bridge;
  std::unique_ptr<Agenda> agenda;
  size_t to_hear = 0;               // the ears' sentences: the run goes on until it has heard them all
  std::vector<SpokenOrder> spoken;  // every speech.heard so far, as add_spoken_orders read it
  bool registered = false;

  ~Impl() {
    bridge.reset();
    server.reset();
    rt.reset();
    if (registered) sim::unregister_world(world);
  }
};

AgendaSession::AgendaSession(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
AgendaSession::~AgendaSession() = default;

Agenda& AgendaSession::agenda() { return *impl_->agenda; }
KnowledgeBase& AgendaSession::kb() { return impl_->kb; }
const TaskNetLibrary& AgendaSession::raps() const { return impl_->raps; }
const std::vector<SpokenOrder>& AgendaSession::spoken() const { return impl_->spoken; }
double AgendaSession::duration() const { return impl_->scenario ? impl_->scenario->duration : 0; }

std::unique_ptr<AgendaSession> AgendaSession::open(const SessionOptions& o, Diagnostics& errors) {
  auto s = std::make_unique<Impl>();
  s->world = o.world;
  register_builtin_operators(s->registry);
  register_hw_nodes(s->registry);
  const size_t before = errors.size();
  s->skills = SkillCatalog::load_dir(o.root / "skills", errors);
  for (const fs::path& f : o.tasknets) {
    try {
      s->raps.load_file(f.string(), s->skills);
    } catch (const SyntaxError& e) {
      errors.push_back({e.where().file, "", e.message(), e.where().line, e.where().column});
    }
  }
  if (!o.domain.empty()) {
    try {
      s->planner = planner::StripsPlannerService::from_file(o.domain.string());
    } catch (const SyntaxError& e) {
      errors.push_back({e.where().file, "", e.message(), e.where().line, e.where().column});
    }
  }
  sim::ScenarioResult sc = sim::load_scenario(o.scenario);
  errors.insert(errors.end(), sc.errors.begin(), sc.errors.end());
  const fs::path base = o.root / o.base;
  LoadResult g = load_graph_file(base);
  if (g.ok() && !o.heard.empty()) {
    if (auto n = add_ears(g.graph, o.heard, g.errors)) s->to_hear = *n;
  }
  if (g.ok()) g.errors = validate_graph(g.graph, s->registry);
  errors.insert(errors.end(), g.errors.begin(), g.errors.end());
  if (errors.size() != before) return nullptr;

  s->scenario = std::move(sc.scenario);
  try {  // the world and the engine may still refuse (a second session on one world name)
    return finish_open(std::move(s), o, std::move(g.graph));
  } catch (const std::exception& e) {
    errors.push_back({"", "", e.what()});
    return nullptr;
  }
}

std::unique_ptr<AgendaSession> AgendaSession::finish_open(std::unique_ptr<Impl> s, const SessionOptions& o,
                                                          GraphSpec base_graph) {
  if (sim::find_world(s->world))
    throw std::runtime_error("a simulator world named \"" + s->world +
                             "\" is open already: one session per world name");
  sim::register_world(s->world, std::make_shared<sim::World>(*s->scenario));
  s->registered = true;
  s->rt = std::make_unique<Runtime>(s->registry, base_graph, RunOptions{.deterministic = true});
  s->server = std::make_unique<skills::SkillServer>(*s->rt, std::move(base_graph));  // with the ears
  s->bridge = std::make_unique<SkillBridge>(*s->rt, *s->server, s->skills, &s->kb, o.root);
  for (const auto& [skill, file] : o.behaviours)
    if (const SkillDecl* d = s->skills.find(skill)) {
      skills::SkillBinding b = binding_of(*d, o.root);
      b.behaviour = file;
      s->server->declare(std::move(b));
    }
  s->agenda = std::make_unique<Agenda>(s->raps, s->skills, s->kb, s->planner.get());
  return std::unique_ptr<AgendaSession>(new AgendaSession(std::move(s)));
}

double AgendaSession::run(double until, const std::function<void(const TraceEntry&)>& progress) {
  Impl& s = *impl_;
  if (until <= 0) until = duration();
  double now = 0;
  size_t shown = s.agenda->trace().entries().size();
  std::vector<AgendaEvent> refused;  // the bridge's skill.failed answers, for the next step
  auto report = [&] {
    const auto& entries = s.agenda->trace().entries();
    for (; shown < entries.size(); ++shown)
      if (progress) progress(entries[shown]);
  };
  s.rt->on_wave([&](const WaveMeta& m) {
    now = std::max(now, m.stamp);
    if (m.stamp >= until) s.rt->stop();
  });
  s.rt->on_boundary([&](int64_t) {
    std::vector<AgendaEvent> events = std::exchange(refused, {});
    std::vector<AgendaEvent> from_skills = s.bridge->take_events();
    events.insert(events.end(), from_skills.begin(), from_skills.end());
    for (SpokenOrder& o : add_spoken_orders(*s.agenda, events)) s.spoken.push_back(std::move(o));
    std::vector<AgendaCommand> commands = s.agenda->step(now, events);
    refused = s.bridge->execute(commands);
    if (s.planner) s.planner->wait_all();
    report();
    if (s.agenda->idle() && refused.empty() && s.spoken.size() >= s.to_hear) s.rt->stop();
  });
  s.rt->run();
  s.rt->on_boundary({});
  s.rt->on_wave({});
  report();
  return now;
}

}  // namespace fovea::seq
