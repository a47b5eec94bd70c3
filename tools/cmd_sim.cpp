// `fovea sim SCENARIO GRAPH`: runs a graph in the simulated world on the virtual clock (the
// runtime's deterministic mode) and writes, under --out: the camera frames of every sim.camera
// (frames/<node>/<port>_<seq>.png), the events as JSON lines (events.jsonl: the world's scripted
// events and the graph's, in time order), a top-down map with the robot's and persons' paths
// (map.png) and per-node statistics (stats.json). Same scenario and seed: the same bytes.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <mutex>
#include <set>

#include <opencv2/imgcodecs.hpp>

#include "engine/runtime.hpp"
#include "hw/sim/map.hpp"
#include "hw/sim/world_registry.hpp"
#include "tools/cli.hpp"
#include "tools/run_report.hpp"

namespace fovea::cli {

namespace {

namespace fs = std::filesystem;

struct SimArgs {
  std::string scenario, graph, out = "sim-out";
  GraphOptions graph_options;
  double seconds = 0;
  int64_t seed = -1;
  int threads = 0;
  bool quiet = false;
};

// Registers the world for the run and removes it afterwards, whatever happens.
class WorldScope {
 public:
  WorldScope(std::set<std::string> names, std::shared_ptr<sim::World> world) : names_(std::move(names)) {
    for (const auto& n : names_) sim::register_world(n, world);
  }
  ~WorldScope() {
    for (const auto& n : names_) sim::unregister_world(n);
  }
  WorldScope(const WorldScope&) = delete;
  WorldScope& operator=(const WorldScope&) = delete;

 private:
  std::set<std::string> names_;
};

// A frame writer on every image output of every sim.camera of the graph.
void add_frame_writers(GraphSpec& graph, const fs::path& frames_dir) {
  std::vector<NodeDecl> writers;
  for (const auto& [id, decl] : graph.nodes) {
    if (decl.type != "sim.camera") continue;
    bool stereo = decl.params.value("mode", "mono") == "stereo";
    for (const char* port : {"image", "right"}) {
      if (std::string(port) == "right" && !stereo) continue;
      NodeDecl w;
      w.id = "sim_frames_" + id + "_" + port;
      w.type = "io.image_writer";
      w.params = {{"path", (frames_dir / id / (std::string(port) + "_%05d.png")).string()}};
      w.file = "(fovea sim)";
      w.pointer = "/nodes/" + w.id;
      w.base_dir = frames_dir;
      graph.edges.push_back({{id, port}, {w.id, "image"}, w.file, w.pointer});
      writers.push_back(std::move(w));
    }
  }
  for (auto& w : writers) graph.nodes.emplace(w.id, std::move(w));
}

Event world_event(const sim::WorldEvent& e) {
  Event ev;
  ev.name = e.name;
  ev.node = "world";
  ev.stamp = e.at;
  ev.payload = e.payload;
  return ev;
}

int count_files(const fs::path& dir) {
  int n = 0;
  std::error_code ec;
  if (fs::is_directory(dir, ec))
    for (const auto& e : fs::recursive_directory_iterator(dir, ec)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

int run_sim(const SimArgs& a, const GlobalOptions& g) {
  sim::ScenarioResult sr = sim::load_scenario(a.scenario);
  if (!sr.ok()) {
    print_diagnostics(sr.errors);
    return kUsage;
  }
  if (a.seed >= 0) sr.scenario.seed = static_cast<uint64_t>(a.seed);
  const double duration = a.seconds > 0 ? a.seconds : sr.scenario.duration;
  auto world = std::make_shared<sim::World>(std::move(sr.scenario));
  world->set_duration(duration);

  Registry registry = make_registry(g);
  const fs::path out = fs::absolute(a.out);
  LoadOptions load = a.graph_options.load_options();
  load.args.try_emplace("out", out.string());  // a graph's ${out} is the run's folder unless --arg says otherwise
  LoadResult lr = load_graph_file(a.graph, load);
  if (!lr.ok()) {
    print_diagnostics(lr.errors);
    return kUsage;
  }
  std::error_code ec;
  fs::remove_all(out / "frames", ec);  // a shorter run must not leave an older run's frames behind
  fs::create_directories(out, ec);
  if (ec) {
    std::cerr << "fovea sim: cannot create " << out.string() << ": " << ec.message() << "\n";
    return kRuntimeFailure;
  }
  std::set<std::string> names{"sim"};
  for (const auto& [id, decl] : lr.graph.nodes)
    if (decl.type == "sim.camera") names.insert(decl.params.value("world", "sim"));
  add_frame_writers(lr.graph, out / "frames");
  if (Diagnostics d = validate_graph(lr.graph, registry); !d.empty()) {
    print_diagnostics(d);
    return kUsage;
  }
  WorldScope scope(names, world);

  RunOptions opt;
  opt.deterministic = true;
  opt.threads = a.threads;
  std::unique_ptr<Runtime> rt = make_runtime(registry, std::move(lr.graph), opt, a.graph);
  if (!rt) return kUsage;

  std::ofstream events(out / "events.jsonl", std::ios::binary);
  std::mutex mu;
  std::vector<Event> pending;  // the graph's events of the wave being completed
  int64_t n_events = 0, n_errors = 0;
  size_t next_world = 0;
  std::vector<BasePose> path;
  const auto& timeline = world->timeline();
  auto write = [&](const Event& e) {
    events << to_json(e).dump() << "\n";
    ++n_events;
  };
  auto flush_world = [&](double until) {
    while (next_world < timeline.size() && timeline[next_world].at <= until) write(world_event(timeline[next_world++]));
    for (const auto& e : world->take_device_events()) write(world_event(e));
  };
  rt->bus().subscribe({}, {}, [&](const Event& e) {
    std::lock_guard lock(mu);
    pending.push_back(e);
    if (e.name == "node.error" && ++n_errors <= 20)
      std::cerr << "error: " << e.node << " wave " << e.seq << ": " << e.payload.value("message", "") << "\n";
  });
  const bool progress = !a.quiet && isatty(STDERR_FILENO);
  auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  double sim_time = 0;
  Runtime* runtime = rt.get();
  rt->on_wave([&](const WaveMeta& m) {
    std::lock_guard lock(mu);
    sim_time = std::max(sim_time, m.stamp);
    flush_world(m.stamp);
    for (const auto& e : pending) write(e);
    pending.clear();
    sim::RobotState r = world->robot_at(m.stamp);
    path.push_back(r.pose);
    if (m.stamp >= duration) runtime->stop();  // graphs without a sim.camera end here
    auto now = std::chrono::steady_clock::now();
    if (progress && now - last > std::chrono::milliseconds(250)) {
      last = now;
      double wall = std::chrono::duration<double>(now - t0).count();
      std::fprintf(stderr, "\r\033[Ksim %.1f / %.1f s  waves %lld  %.2fx real time", m.stamp, duration,
                   static_cast<long long>(runtime->waves_completed()), wall > 0 ? m.stamp / wall : 0.0);
    }
  });
  try {
    rt->run();
  } catch (const std::exception& e) {
    std::cerr << "fovea sim: " << e.what() << "\n";
    return kRuntimeFailure;
  }
  double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) std::fprintf(stderr, "\r\033[K");
  {
    std::lock_guard lock(mu);
    for (const auto& e : pending) write(e);
    flush_world(duration);
  }
  events.close();
  cv::Mat map = sim::draw_map(*world, path, duration);
  if (!cv::imwrite((out / "map.png").string(), map)) {
    std::cerr << "fovea sim: cannot write " << (out / "map.png").string() << "\n";
    return kRuntimeFailure;
  }
  write_stats_json((out / "stats.json").string(), *rt, wall);
  if (!a.quiet) {
    int frames = count_files(out / "frames");
    std::cerr << "fovea sim: " << world->scenario().name << " (seed " << world->seed() << "): " << duration
              << " s simulated in " << wall << " s wall (" << (wall > 0 ? duration / wall : 0) << "x real time)\n"
              << "  " << frames << " frames in " << (out / "frames").string() << "\n  " << n_events << " events in "
              << (out / "events.jsonl").string() << "\n  map " << (out / "map.png").string() << "\n";
    print_summary(std::cerr, *rt, wall);
  }
  return n_errors > 0 ? kRuntimeFailure : kOk;
}

}  // namespace

void add_sim(CLI::App& app, GlobalOptions& g) {
  auto a = std::make_shared<SimArgs>();
  auto* cmd = app.add_subcommand("sim", "run a graph in a simulated world (scenario) on the virtual clock");
  cmd->add_option("scenario", a->scenario, "scenario file (JSON, graphs/scenarios/)")
      ->required()
      ->check(CLI::ExistingFile);
  cmd->add_option("graph", a->graph, "graph file (JSON) with sim.camera sources")->required()->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out, "output folder: frames/, events.jsonl, map.png, stats.json")->capture_default_str();
  cmd->add_option("--seconds", a->seconds, "simulated seconds to run (default: the scenario's duration)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--seed", a->seed, "seed for noise (default: the scenario's)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", a->threads, "worker threads (0 = all cores); the output is the same at any count")
      ->check(CLI::Range(0, 256));
  a->graph_options.add_to(cmd);
  cmd->add_flag("-q,--quiet", a->quiet, "no progress line and no summary");
  cmd->callback([a, &g] { throw ExitWith{run_sim(*a, g)}; });
}

}  // namespace fovea::cli
