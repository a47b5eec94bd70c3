// `fovea run GRAPH`: runs a graph until its file sources end, --max-frames, or Ctrl-C.
#include <pthread.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <iostream>
#include <mutex>
#include <thread>

#include "engine/runtime.hpp"
#include "tools/cli.hpp"
#include "tools/run_report.hpp"

namespace fovea::cli {

namespace {

// Stops the runtime on SIGINT/SIGTERM: the signals are blocked in every thread and one thread
// waits for them with sigwait, so stop() runs in a normal context, not in a signal handler.
class SignalStop {
 public:
  explicit SignalStop(Runtime& rt) {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    sigaddset(&set_, SIGUSR1);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
    thread_ = std::thread([this, &rt] {
      int sig = 0;
      sigwait(&set_, &sig);
      if (sig != SIGUSR1) {
        signalled_ = sig;
        rt.stop();
      }
    });
  }
  ~SignalStop() {
    pthread_kill(thread_.native_handle(), SIGUSR1);
    thread_.join();
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  int signalled() const { return signalled_; }

 private:
  sigset_t set_{}, old_{};
  std::thread thread_;
  std::atomic<int> signalled_{0};
};

struct RunArgs {
  std::string graph;
  GraphOptions graph_options;
  bool deterministic = false;
  int threads = 0;
  int64_t max_frames = 0;
  bool quiet = false;
  std::string stats_json;
};

int run(const RunArgs& a, const GlobalOptions& g) {
  Registry registry = make_registry(g);
  std::optional<GraphSpec> graph = load_checked(a.graph, registry, a.graph_options);
  if (!graph) return kUsage;
  RunOptions opt;
  opt.deterministic = a.deterministic;
  opt.threads = a.threads;
  opt.max_frames = a.max_frames;
  std::unique_ptr<Runtime> rt = make_runtime(registry, std::move(*graph), opt, a.graph);
  if (!rt) return kUsage;
  int64_t errors = 0;
  std::mutex err_mu;
  rt->bus().subscribe({"node.error"}, {}, [&](const Event& e) {
    std::lock_guard lock(err_mu);
    if (++errors <= 20) std::cerr << "error: " << e.node << " wave " << e.seq << ": " << e.payload.value("message", "") << "\n";
    if (errors == 21) std::cerr << "error: further node errors are counted, not printed\n";
  });
  Progress progress(*rt, !a.quiet && isatty(STDERR_FILENO));
  int signalled = 0;
  {
    SignalStop stop(*rt);
    try {
      rt->run();
    } catch (const std::exception& e) {
      std::cerr << "fovea run: " << e.what() << "\n";
      return kRuntimeFailure;
    }
    signalled = stop.signalled();
  }
  progress.finish();
  if (!a.quiet) print_summary(std::cerr, *rt, progress.elapsed());
  if (!a.stats_json.empty()) write_stats_json(a.stats_json, *rt, progress.elapsed());
  if (signalled) std::cerr << "stopped by signal " << signalled << "\n";
  return errors > 0 ? kRuntimeFailure : kOk;
}

}  // namespace

void add_run(CLI::App& app, GlobalOptions& g) {
  auto a = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "run a graph until its file sources end, --max-frames, or Ctrl-C");
  cmd->add_option("graph", a->graph, "graph file (JSON)")->required()->check(CLI::ExistingFile);
  a->graph_options.add_to(cmd);
  cmd->add_flag("--deterministic", a->deterministic,
                "virtual clock, one wave at a time: same inputs give the same outputs byte for byte");
  cmd->add_option("--threads", a->threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 256));
  cmd->add_option("--max-frames", a->max_frames, "stop each source after N frames (0 = no limit)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("-q,--quiet", a->quiet, "no progress line and no summary");
  cmd->add_option("--stats-json", a->stats_json, "write per-node statistics to this file at the end");
  cmd->callback([a, &g] { throw ExitWith{run(*a, g)}; });
}

}  // namespace fovea::cli
