// `fovea eval-recognition`: the paper's table 1 in the simulator (tools/eval_recognition.hpp):
// recognition rate and false classifications per driving speed, over many seeded runs.
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "tools/cli.hpp"
#include "tools/eval_recognition.hpp"

namespace fovea::cli {
namespace {

namespace fs = std::filesystem;

struct EvalArgs {
  std::string graph = "graphs/behaviours/recognize.json";
  std::string out = "build/eval-recognition";
  std::string robot;
  std::vector<double> speeds{0, 0.1, 0.2, 0.3};
  int runs = 160;
  uint64_t seed = 1;
  int first_run = 0;
  std::string markdown;
  std::string dump;
  bool quiet = false;
};

int run_eval(const EvalArgs& a, const GlobalOptions& g) {
  Registry registry = make_registry(g);
  RecognitionOptions opt;
  opt.graph = a.graph;
  opt.scratch = fs::absolute(a.out);
  if (!a.robot.empty()) opt.robot = fs::absolute(a.robot);
  opt.speeds = a.speeds;
  opt.runs = a.runs;
  opt.seed = a.seed;
  opt.first_run = a.first_run;
  if (!a.dump.empty()) opt.dump = fs::absolute(a.dump);
  const bool tty = isatty(STDERR_FILENO);
  if (!a.quiet)
    opt.progress = [tty](const std::string& line) {
      if (tty) std::fprintf(stderr, "\r\033[K%s", line.c_str());
      else std::fprintf(stderr, "%s\n", line.c_str());
    };
  std::vector<SpeedResult> results;
  try {
    results = run_recognition(registry, opt);
  } catch (const std::exception& e) {
    if (tty && !a.quiet) std::fprintf(stderr, "\r\033[K");
    std::cerr << "fovea eval-recognition: " << e.what() << "\n";
    return kRuntimeFailure;
  }
  if (tty && !a.quiet) std::fprintf(stderr, "\r\033[K");
  for (const auto& r : results) {
    std::printf(
        "speed=%.3f runs=%d frames=%lld in_view=%lld recognised=%lld rate=%.4f whole=%lld whole_recognised=%lld "
        "whole_rate=%.4f false=%lld ms_per_frame=%.2f\n",
        r.speed, r.runs, static_cast<long long>(r.frames), static_cast<long long>(r.in_view),
        static_cast<long long>(r.recognised), r.rate(), static_cast<long long>(r.whole_in_view),
        static_cast<long long>(r.whole_recognised), r.whole_rate(), static_cast<long long>(r.false_classifications),
        r.ms_per_frame);
    for (const auto& e : r.examples) std::printf("; false: %s\n", e.c_str());
  }
  const std::string table = recognition_table(results);
  if (!a.markdown.empty()) {
    std::ofstream md(a.markdown);
    md << table;
    if (!md) {
      std::cerr << "fovea eval-recognition: cannot write " << a.markdown << "\n";
      return kRuntimeFailure;
    }
  }
  if (!a.quiet) std::cerr << table;
  return kOk;
}

}  // namespace

void add_eval_recognition(CLI::App& app, GlobalOptions& g) {
  auto a = std::make_shared<EvalArgs>();
  auto* cmd = app.add_subcommand(
      "eval-recognition",
      "the paper's table 1 in the simulator: recognition rate and false classifications per driving speed");
  cmd->add_option("--graph", a->graph,
                  "recognition graph: a sim.camera \"cam\" and an io.jsonl_sink of classified objects at "
                  "${out}/objects.jsonl")
      ->capture_default_str()
      ->check(CLI::ExistingFile);
  cmd->add_option("--runs", a->runs, "seeded runs per speed")->capture_default_str()->check(CLI::Range(1, 100000));
  cmd->add_option("--speeds", a->speeds, "driving speeds (m/s)")->delimiter(',')->capture_default_str();
  cmd->add_option("--seed", a->seed,
                  "layout family: run r at the i-th speed has seed S*1000003 + i*10007 + r, so different S give "
                  "disjoint seeds (tune on one, report on another)")
      ->capture_default_str();
  cmd->add_option("--first-run", a->first_run,
                  "index of the first run (seeds as above): --first-run 80 --runs 80 is the second half of 160 runs")
      ->capture_default_str()
      ->check(CLI::Range(0, 1000000));
  cmd->add_option("--robot", a->robot, "robot description (default: graphs/robots/b21.json beside the graph's folder)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--out", a->out,
                  "scratch folder for the runs' files (each process works in a folder of its own in it)")
      ->capture_default_str();
  cmd->add_option("--dump", a->dump,
                  "keep every run's scenario, ground truth per frame and graph output (JSON lines) in this folder");
  cmd->add_option("--markdown", a->markdown, "also write the table as markdown to this file");
  cmd->add_flag("-q,--quiet", a->quiet, "no progress and no table on stderr");
  cmd->callback([a, &g] { throw ExitWith{run_eval(*a, g)}; });
}

}  // namespace fovea::cli
