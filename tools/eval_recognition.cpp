#include "tools/eval_recognition.hpp"

#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

#include "engine/graph.hpp"
#include "engine/runtime.hpp"
#include "hw/sim/ground_truth.hpp"
#include "hw/sim/world_registry.hpp"

namespace fovea::cli {

namespace fs = std::filesystem;

namespace {

// Deterministic on every platform (std:: distributions are not): splitmix64 and 53-bit doubles.
class Rng {
 public:
  explicit Rng(uint64_t seed) : s_(seed) {}
  uint64_t next() {
    uint64_t z = (s_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * static_cast<double>(next() >> 11) * 0x1.0p-53; }
  size_t pick(size_t n) { return static_cast<size_t>(next() % n); }

 private:
  uint64_t s_;
};

struct Kind {
  const char* type;
  std::vector<const char*> colors;
};

// The paper's kinds on the floor, in colours of graphs/models/colors.json the simulator can paint.
const std::vector<Kind>& kinds() {
  static const std::vector<Kind> k = {{"ball", {"red", "blue", "yellow", "green", "orange"}},
                                      {"bottle", {"green", "blue", "red"}},
                                      {"cylinder", {"yellow", "blue", "red"}},
                                      {"trashcan", {"blue", "yellow"}},
                                      {"block", {"green", "orange", "red"}}};
  return k;
}

json object_json(const std::string& name, const std::string& type, const std::string& color, double x, double y,
                 Rng& rng) {
  json o = {{"name", name}, {"type", type}, {"color", color}, {"pos", {x, y}}};
  if (type == "ball") o["diameter"] = rng.uniform(0.2, 0.3);
  else if (type == "bottle") o["diameter"] = 0.08, o["height"] = 0.3;
  else if (type == "cylinder") o["diameter"] = 0.25, o["height"] = 0.5;
  else if (type == "trashcan") o["diameter"] = 0.35, o["height"] = 0.6;
  else if (type == "block") o["size"] = {0.3, 0.3, 0.3}, o["yaw"] = rng.uniform(0, 1.5);
  return o;
}

// The radius of the circle the object stands on (a block's half diagonal).
double footprint_radius(const json& o) {
  if (o.contains("size")) return 0.5 * std::hypot(o["size"][0].get<double>(), o["size"][1].get<double>());
  return 0.5 * o.value("diameter", 0.0);
}

}  // namespace

json recognition_scenario(double speed, uint64_t seed, const std::string& robot, const RecognitionSetup& setup) {
  Rng rng(seed);
  const double travel = speed * setup.seconds;
  // Objects along the path, at least 0.7 m apart along it, 1.2–3.0 m to its left: each passes
  // through the field of view at some time of the run (at 0 m/s only those beside the start).
  // When standing still five objects do not fit 0.7 m apart into 2.4 m; then the last try stands,
  // but never inside another object: it is moved (x and distance drawn again) until its footprint
  // keeps kClearance from every other one. Layouts that keep the spacing draw no extra numbers.
  constexpr double kClearance = 0.05;
  json objects = json::array();
  std::vector<double> xs;
  for (int i = 0; i < setup.objects; ++i) {
    double x = 0;
    for (int attempt = 0; attempt < 50; ++attempt) {
      x = rng.uniform(-1.2, 1.2 + travel);
      bool apart = true;
      for (double o : xs) apart = apart && std::abs(o - x) >= 0.7;
      if (apart) break;
    }
    const Kind& k = kinds()[rng.pick(kinds().size())];
    const std::string color = k.colors[rng.pick(k.colors.size())];
    json o = object_json("o" + std::to_string(i), k.type, color, x, rng.uniform(1.2, 3.0), rng);
    const auto clashes = [&] {
      for (const auto& other : objects) {
        const double gap = std::hypot(o["pos"][0].get<double>() - other["pos"][0].get<double>(),
                                      o["pos"][1].get<double>() - other["pos"][1].get<double>());
        if (gap < footprint_radius(o) + footprint_radius(other) + kClearance) return true;
      }
      return false;
    };
    for (int attempt = 0; attempt < 1000 && clashes(); ++attempt)
      o["pos"] = {rng.uniform(-1.2, 1.2 + travel), rng.uniform(1.2, 3.0)};
    if (clashes()) throw std::runtime_error("recognition_scenario: no room for object " + std::to_string(i));
    xs.push_back(o["pos"][0].get<double>());
    objects.push_back(std::move(o));
  }
  json lights = json::array(
      {{{"name", "window"},
        {"type", "window"},
        {"pos", {1.5 + travel / 2, 5.44, 1.5}},
        {"normal", {0, -1}},
        {"width", 2.0},
        {"height", 1.4},
        {"intensity", 1.0},
        {"range", 5}},
       {{"name", "lamp1"}, {"type", "lamp"}, {"pos", {-1.0, 2.0, 2.5}}, {"intensity", 0.8}, {"range", 3.5}},
       {{"name", "lamp2"}, {"type", "lamp"}, {"pos", {2.5, 2.5, 2.5}}, {"intensity", 0.8}, {"range", 3.5}},
       {{"name", "lamp3"}, {"type", "lamp"}, {"pos", {5.0, 1.5, 2.5}}, {"intensity", 0.7}, {"range", 3.5}}});
  std::ostringstream name;
  name << "table1-v" << speed << "-seed" << seed;
  return {{"fovea_scenario", 1},
          {"name", name.str()},
          {"seed", seed},
          {"duration", setup.seconds},
          {"robot",
           {{"description", robot},
            {"start", {{"x", 0}, {"y", 0}, {"heading", 0}}},
            {"ptu", {{"pan", setup.pan}, {"tilt", setup.tilt}}},
            {"drive", json::array({{{"at", 0}, {"v", speed}, {"w", 0}}})}}},
          {"camera", {{"rate", setup.rate}, {"exposure", setup.exposure}, {"noise", setup.noise}}},
          {"world",
           {{"ambient", 0.3},
            {"floor", "lightgrey"},
            {"ceiling", "white"},
            {"ceiling_height", 2.6},
            {"rooms", json::array({{{"name", "hall"}, {"min", {-4, -2.5}}, {"max", {8, 5.5}}}})},
            {"lights", lights},
            {"objects", objects}}}};
}

namespace {

struct Seen {
  std::vector<sim::ObjectInView> objects;
};

bool matches(const sim::ObjectInView& truth, const json& o, double grow) {
  if (!o.contains("centroid")) return false;
  const double x = o["centroid"][0].get<double>(), y = o["centroid"][1].get<double>();
  return x >= truth.box[0] - grow && x <= truth.box[0] + truth.box[2] + grow && y >= truth.box[1] - grow &&
         y <= truth.box[1] + truth.box[3] + grow;
}

// For tuning: the run's scenario, its ground truth per frame and every JSON-lines file the graph
// wrote (objects, and whatever else a tracing graph logs), named after the scenario.
void dump_run(const RecognitionOptions& opt, const fs::path& scratch, const json& scenario,
              const std::map<int64_t, Seen>& truth) {
  fs::create_directories(opt.dump);
  const std::string stem = (opt.dump / scenario["name"].get<std::string>()).string();
  std::ofstream(stem + ".scenario.json") << scenario.dump() << "\n";
  std::ofstream t(stem + ".truth.jsonl");
  for (const auto& [seq, s] : truth) {
    json objects = json::array();
    for (const auto& o : s.objects)
      objects.push_back({{"index", o.index},
                         {"type", o.type},
                         {"color", o.color},
                         {"box", {o.box[0], o.box[1], o.box[2], o.box[3]}},
                         {"visible", o.visible},
                         {"sampled", o.sampled},
                         {"whole", o.whole},
                         {"distance", o.distance}});
    t << json{{"seq", seq}, {"objects", objects}}.dump() << "\n";
  }
  for (const auto& e : fs::directory_iterator(scratch))
    if (e.path().extension() == ".jsonl")
      fs::copy_file(e.path(), stem + "." + e.path().filename().string(), fs::copy_options::overwrite_existing);
}

// A folder of this process's own under the scratch folder, removed when done: two evaluations
// started with one --out (the benchmark split over two processes) would otherwise read each
// other's half-written graph output.
struct OwnScratch {
  fs::path path;
  explicit OwnScratch(const fs::path& under) {
    fs::create_directories(under);
    std::random_device random;  // the pid alone may repeat (a killed run's folder, containers)
    do path = under / ("pid-" + std::to_string(::getpid()) + "-" + std::to_string(random() % 100000));
    while (!fs::create_directory(path));
  }
  ~OwnScratch() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  OwnScratch(const OwnScratch&) = delete;
  OwnScratch& operator=(const OwnScratch&) = delete;
};

}  // namespace

std::vector<SpeedResult> run_recognition(const Registry& registry, const RecognitionOptions& opt) {
  std::vector<SpeedResult> results;
  const fs::path robot =
      opt.robot.empty() ? fs::absolute(opt.graph).parent_path().parent_path() / "robots" / "b21.json" : opt.robot;
  const OwnScratch own(opt.scratch);
  const fs::path& scratch = own.path;
  const fs::path objects_file = scratch / "objects.jsonl";
  for (size_t si = 0; si < opt.speeds.size(); ++si) {
    SpeedResult res;
    res.speed = opt.speeds[si];
    double wall = 0;
    for (int run = 0; run < opt.runs; ++run) {
      const uint64_t seed = opt.seed * 1000003ull + si * 10007ull + static_cast<uint64_t>(opt.first_run + run);
      const json scenario = recognition_scenario(res.speed, seed, robot.string());
      auto sr = sim::load_scenario_text(scenario.dump(), scenario["name"].get<std::string>() + ".json", scratch);
      if (!sr.ok())
        throw std::runtime_error("scenario " + scenario["name"].get<std::string>() + ": " + format(sr.errors.front()));
      auto world = std::make_shared<sim::World>(std::move(sr.scenario));
      world->set_duration(kSetup.seconds);
      LoadOptions load;
      load.args["out"] = scratch.string();
      LoadResult lr = load_graph_file(opt.graph, load);
      if (lr.ok()) lr.errors = validate_graph(lr.graph, registry);
      if (!lr.ok()) throw std::runtime_error(format(lr.errors.front()));
      fs::remove(objects_file);
      sim::register_world("sim", world);
      std::map<int64_t, Seen> truth;  // by camera frame
      {
        Runtime rt(registry, std::move(lr.graph), RunOptions{.deterministic = true});
        Runtime* runtime = &rt;
        rt.on_wave([&](const WaveMeta& m) {
          if (m.source == "cam") {
            truth[m.seq].objects = sim::objects_in_view(*world, world->robot_at(m.stamp), 0, m.stamp);
          }
          if (m.stamp >= kSetup.seconds) runtime->stop();
        });
        auto t0 = std::chrono::steady_clock::now();
        rt.run();
        wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      }
      sim::unregister_world("sim");
      // Score: per object of the run, was it ever in view, and ever classified right?
      std::set<size_t> in_view, recognised, whole;
      for (const auto& [seq, s] : truth)
        for (const auto& o : s.objects) {
          in_view.insert(o.index);
          if (o.whole && o.visible >= kClearFraction * o.sampled) whole.insert(o.index);
        }
      std::ifstream in(objects_file);
      if (!in)
        throw std::runtime_error("the graph wrote no " + objects_file.string() +
                                 " (an io.jsonl_sink at ${out}/objects.jsonl)");
      for (std::string line; std::getline(in, line);) {
        const json p = json::parse(line);
        if (p.value("source", "") != "cam") continue;
        const auto it = truth.find(p["seq"].get<int64_t>());
        const std::vector<sim::ObjectInView> none;
        const auto& visible = it == truth.end() ? none : it->second.objects;
        for (const auto& o : p["value"]) {
          bool right = false;
          for (const auto& t : visible)
            if (matches(t, o, 12) && o.value("type", "") == t.type && o.value("color", "") == t.color) {
              recognised.insert(t.index);
              right = true;
            }
          if (!right) {
            ++res.false_classifications;
            if (res.examples.size() < 5)
              res.examples.push_back(scenario["name"].get<std::string>() + " frame " + p["seq"].dump() + ": " +
                                     o.value("type", "?") + "/" + o.value("color", "?") + " at " +
                                     o.value("centroid", json()).dump());
          }
        }
      }
      if (!opt.dump.empty()) dump_run(opt, scratch, scenario, truth);
      res.frames += static_cast<int64_t>(truth.size());
      res.in_view += static_cast<int64_t>(in_view.size());
      res.recognised += static_cast<int64_t>(recognised.size());
      res.whole_in_view += static_cast<int64_t>(whole.size());
      for (size_t i : whole) res.whole_recognised += recognised.count(i) ? 1 : 0;
      ++res.runs;
      if (opt.progress) {
        std::ostringstream line;
        line << "speed " << res.speed << " m/s run " << (run + 1) << "/" << opt.runs << ": " << recognised.size() << "/"
             << in_view.size() << " recognised, " << res.false_classifications << " false so far";
        opt.progress(line.str());
      }
    }
    res.ms_per_frame = res.frames ? 1000.0 * wall / static_cast<double>(res.frames) : 0;
    results.push_back(std::move(res));
  }
  return results;
}

std::string recognition_table(const std::vector<SpeedResult>& results) {
  std::ostringstream t;
  t << "| speed (mm/s) | runs | frames | objects in view | recognised | rate | seen whole | recognised | rate (whole) "
       "| false classifications | ms/frame |\n"
       "|---|---|---|---|---|---|---|---|---|---|---|\n";
  char buf[256];
  for (const auto& r : results) {
    std::snprintf(buf, sizeof buf,
                  "| %.0f | %d | %lld | %lld | %lld | %.1f %% | %lld | %lld | %.1f %% | %lld | %.2f |\n",
                  r.speed * 1000, r.runs, static_cast<long long>(r.frames), static_cast<long long>(r.in_view),
                  static_cast<long long>(r.recognised), 100 * r.rate(), static_cast<long long>(r.whole_in_view),
                  static_cast<long long>(r.whole_recognised), 100 * r.whole_rate(),
                  static_cast<long long>(r.false_classifications), r.ms_per_frame);
    t << buf;
  }
  return t.str();
}

}  // namespace fovea::cli
