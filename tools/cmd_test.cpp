// `fovea test CASE_DIR...`: golden graph tests. A case is a folder with `graph.json`, its inputs,
// `expected/`, and optionally `case.json`:
//   {"args": {...}, "number_tolerance": 1e-6, "pixel_tolerance": 0, "max_frames": 0, "threads": 0}
// The graph runs deterministically with ${out} set to a fresh folder; everything written there
// is compared with expected/ (tools/golden.hpp). --update rewrites expected/ from the outputs.
// A case may hold a rewire script, `rewire.jsonl`: control requests keyed to wave numbers, run
// between two waves (tools/rewire_script.hpp); their replies go to ${out}/replies.jsonl.
#include <unistd.h>

#include <fstream>
#include <iostream>

#include "engine/runtime.hpp"
#include "tools/cli.hpp"
#include "tools/golden.hpp"
#include "tools/rewire_script.hpp"

namespace fovea::cli {

namespace fs = std::filesystem;

namespace {

struct TestArgs {
  std::vector<std::string> cases;
  bool update = false;
  int threads = 0;
  std::string keep;
};

fs::path fresh_dir(const std::string& name) {
  static int counter = 0;
  fs::path p = fs::temp_directory_path() /
               ("fovea-test-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + "-" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// case.json: every key known and of its type, so a misspelt tolerance is an error, not a default.
std::string check_case_config(const json& cfg) {
  for (const auto& [k, v] : cfg.items()) {
    if (k == "args") {
      if (!v.is_object()) return "\"args\" must be an object of placeholder values";
    } else if (k == "number_tolerance") {
      if (!v.is_number() || v.get<double>() < 0) return "\"number_tolerance\" must be a number >= 0";
    } else if (k == "pixel_tolerance" || k == "max_frames" || k == "threads") {
      if (!v.is_number_unsigned()) return "\"" + k + "\" must be an integer >= 0";
    } else {
      return "unknown key \"" + k + "\" (known: args, number_tolerance, pixel_tolerance, max_frames, threads)";
    }
  }
  return {};
}

// Runs one case; returns true when it passed (or was updated), else prints why.
bool run_case(const fs::path& dir, const TestArgs& a, const Registry& registry) {
  std::string name = dir.filename().string();
  if (name.empty()) name = dir.parent_path().filename().string();
  fs::path graph = dir / "graph.json";
  if (!fs::exists(graph)) {
    std::cout << "FAIL " << name << ": no graph.json in " << dir.string() << "\n";
    return false;
  }
  json cfg = json::object();
  if (fs::exists(dir / "case.json")) {
    std::ifstream in(dir / "case.json");
    cfg = json::parse(in, nullptr, false);
    if (!cfg.is_object()) {
      std::cout << "FAIL " << name << ": case.json is not a JSON object\n";
      return false;
    }
    if (auto why = check_case_config(cfg); !why.empty()) {
      std::cout << "FAIL " << name << ": case.json: " << why << "\n";
      return false;
    }
  }
  fs::path out = a.keep.empty() ? fresh_dir(name) : fs::path(a.keep) / name;
  if (!a.keep.empty()) {
    fs::remove_all(out);
    fs::create_directories(out);
  }
  LoadOptions lo;
  if (cfg.contains("args"))
    for (const auto& [k, v] : cfg["args"].items()) lo.args[k] = v;
  lo.args["out"] = out.string();
  LoadResult r = load_and_validate(graph, registry, lo);
  if (!r.ok()) {
    std::cout << "FAIL " << name << ": the graph does not validate\n";
    print_diagnostics(r.errors);
    return false;
  }
  std::optional<RewireScript> script;
  if (fs::exists(dir / "rewire.jsonl")) {
    Diagnostics errs;
    script = RewireScript::load(dir / "rewire.jsonl", errs);
    if (!script) {
      std::cout << "FAIL " << name << ": rewire.jsonl is not a valid script\n";
      print_diagnostics(errs);
      return false;
    }
  }
  RunOptions opt;
  opt.deterministic = true;
  opt.threads = a.threads ? a.threads : cfg.value("threads", 0);
  opt.max_frames = cfg.value("max_frames", 0);
  int errors = 0;
  try {
    Runtime rt(registry, std::move(r.graph), opt);
    rt.bus().subscribe({"node.error"}, {}, [&](const Event& e) {
      if (++errors <= 5) std::cout << "  node.error " << e.node << " wave " << e.seq << ": " << e.payload.value("message", "") << "\n";
    });
    std::unique_ptr<RewireRunner> rewire;
    if (script) rewire = std::make_unique<RewireRunner>(*script, rt, registry, dir, out / "replies.jsonl");
    rt.run();
    if (rewire && !rewire->finish()) {
      std::cout << "FAIL " << name << ": " << rewire->problem() << "\n";
      return false;
    }
  } catch (const std::exception& e) {
    std::cout << "FAIL " << name << ": " << e.what() << "\n";
    return false;
  }
  fs::path expected = dir / "expected";
  if (a.update) {
    fs::remove_all(expected);
    fs::create_directories(expected);
    fs::copy(out, expected, fs::copy_options::recursive);
    std::cout << "UPDATED " << name << " (" << expected.string() << ")\n";
    if (a.keep.empty()) fs::remove_all(out);
    return true;
  }
  if (!fs::is_directory(expected)) {
    std::cout << "FAIL " << name << ": no expected/ folder; run `fovea test --update " << dir.string()
              << "` and review what it writes\n";
    if (a.keep.empty()) fs::remove_all(out);
    return false;
  }
  Tolerances tol;
  tol.number = cfg.value("number_tolerance", 1e-9);
  tol.pixel = cfg.value("pixel_tolerance", 0);
  auto diffs = compare_trees(expected, out, tol);
  if (diffs.empty()) {
    std::cout << "PASS " << name << "\n";
    if (a.keep.empty()) fs::remove_all(out);
    return true;
  }
  std::cout << "FAIL " << name << ": outputs differ from " << expected.string() << "\n";
  for (const auto& d : diffs) std::cout << "  " << d << "\n";
  std::cout << "  (outputs kept in " << out.string() << ")\n";
  return false;
}

}  // namespace

void add_test(CLI::App& app, GlobalOptions& g) {
  auto a = std::make_shared<TestArgs>();
  auto* cmd = app.add_subcommand("test", "run golden cases (a folder with graph.json and expected/) and compare");
  cmd->add_option("cases", a->cases, "case folders")->required()->check(CLI::ExistingDirectory);
  cmd->add_flag("--update", a->update, "rewrite each case's expected/ from this run's outputs");
  cmd->add_option("--threads", a->threads, "worker threads (outputs must not depend on it)");
  cmd->add_option("--keep", a->keep, "write outputs under this folder and keep them");
  cmd->callback([a, &g] {
    Registry registry = make_registry(g);
    int passed = 0, failed = 0;
    for (const auto& c : a->cases) (run_case(c, *a, registry) ? passed : failed)++;
    std::cout << passed << " passed, " << failed << " failed\n";
    throw ExitWith{failed ? kRuntimeFailure : kOk};
  });
}

}  // namespace fovea::cli
