// `fovea serve GRAPH`: runs a graph with a control socket (DESIGN §8, docs/control-protocol.md)
// until SIGINT or SIGTERM; every actuator gets the emergency stop before the process exits.
#include <pthread.h>
#include <spdlog/spdlog.h>
#include <sys/stat.h>

#include <atomic>
#include <cctype>
#include <csignal>
#include <fstream>
#include <iostream>
#include <thread>

#include "engine/control_server.hpp"
#include "engine/control_socket.hpp"
#include "engine/runtime.hpp"
#include "tools/agenda_ops.hpp"
#include "tools/cli.hpp"

namespace fovea::cli {

namespace {

struct ServeArgs {
  std::string graph;
  GraphOptions graph_options;
  std::string socket;
  std::string tcp;
  std::string token_file;
  std::vector<std::string> allow_dirs;
  size_t max_request = control::kDefaultMaxRequest;
  size_t event_queue = control::kDefaultEventQueue;
  int threads = 0;
  bool deterministic = false;
  std::string skills_dir;             // --skills: skill.* ops (tools/skill_ops.hpp)
  std::vector<std::string> tasknets;  // --tasknets: agenda.* ops (tools/agenda_ops.hpp)
};

// SIGINT/SIGTERM are blocked in every thread (the runtime's too: they start later) and taken by
// one thread with sigwait, which then stops the socket loop in a normal context.
class ServeSignals {
 public:
  ServeSignals() {
    sigemptyset(&set_);
    for (int s : {SIGINT, SIGTERM, SIGUSR1}) sigaddset(&set_, s);
    pthread_sigmask(SIG_BLOCK, &set_, &old_);
  }
  void on_signal(control::ControlSocket& socket) {
    thread_ = std::thread([this, &socket] {
      int sig = 0;
      sigwait(&set_, &sig);
      if (sig == SIGUSR1) return;  // our own wake-up at exit
      signalled_ = sig;
      socket.stop();
    });
  }
  // Ends the waiting thread; the signals stay blocked until destruction.
  void stop_waiting() {
    if (thread_.joinable()) {
      pthread_kill(thread_.native_handle(), SIGUSR1);
      thread_.join();
    }
  }
  ~ServeSignals() {
    stop_waiting();
    pthread_sigmask(SIG_SETMASK, &old_, nullptr);
  }
  int signalled() const { return signalled_; }

 private:
  sigset_t set_{}, old_{};
  std::thread thread_;
  std::atomic<int> signalled_{0};
};

std::string read_token(const std::string& file) {
  std::ifstream in(file);
  std::string token((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  while (!token.empty() && std::isspace(static_cast<unsigned char>(token.back()))) token.pop_back();
  if (!in && token.empty()) throw std::runtime_error("cannot read the token file " + file);
  if (token.empty()) throw std::runtime_error("the token file " + file + " is empty");
  struct stat st {};
  if (stat(file.c_str(), &st) == 0 && (st.st_mode & 077) != 0)
    std::cerr << "fovea serve: warning: " << file << " is readable by other users (chmod 600 it)\n";
  return token;
}

int serve(const ServeArgs& a, const GlobalOptions& g) {
  // Refuse a bad TCP set-up before the graph is loaded and configured.
  control::ServerOptions so;
  if (!a.tcp.empty()) {
    if (a.token_file.empty()) {
      std::cerr << "fovea serve: --tcp needs --token-file: TCP clients must say hello with the token\n";
      return kUsage;
    }
    try {
      (void)control::parse_tcp_endpoint(a.tcp);
      so.token = read_token(a.token_file);
    } catch (const std::exception& e) {
      std::cerr << "fovea serve: " << e.what() << "\n";
      return kUsage;
    }
  }
  Registry registry = make_registry(g);
  std::optional<GraphSpec> graph = load_checked(a.graph, registry, a.graph_options);
  if (!graph) return kUsage;
  const GraphSpec served = *graph;  // with its --arg values: the skill server's base
  RunOptions opt;
  opt.deterministic = a.deterministic;
  opt.threads = a.threads;
  opt.keep_alive = true;  // a source that ends leaves the engine up: a transaction may add one
  std::unique_ptr<Runtime> rt = make_runtime(registry, std::move(*graph), opt, a.graph);
  if (!rt) return kUsage;
  so.base_dir = std::filesystem::absolute(a.graph).parent_path();
  for (const auto& d : a.allow_dirs) so.allow_dirs.emplace_back(d);
  so.event_queue = a.event_queue;
  control::SocketOptions sock_opt;
  sock_opt.max_request = a.max_request;
  std::string tcp_bound;
  std::filesystem::path unix_path;
  ServeSignals signals;  // before any thread starts, so every thread inherits the mask
  std::unique_ptr<control::ControlServer> server;
  std::unique_ptr<control::ControlSocket> socket;
  std::unique_ptr<ServeSequencer> sequencer;
  try {
    server = std::make_unique<control::ControlServer>(*rt, registry, so);
    if (!a.skills_dir.empty())
      sequencer = std::make_unique<ServeSequencer>(*server, *rt, served, a.skills_dir, a.tasknets);
    socket = std::make_unique<control::ControlSocket>(*server, sock_opt);
    unix_path = socket->listen_unix(a.socket);
    if (!a.tcp.empty()) tcp_bound = socket->listen_tcp(a.tcp);
  } catch (const std::exception& e) {
    std::cerr << "fovea serve: " << e.what() << "\n";
    return kUsage;
  }
  auto node_errors = std::make_shared<std::atomic<int>>(0);
  rt->bus().subscribe({"node.error"}, {}, [node_errors](const Event& e) {
    if (++*node_errors <= 20) spdlog::warn("{} wave {}: {}", e.node, e.seq, e.payload.value("message", ""));
  });
  try {
    rt->start();
  } catch (const std::exception& e) {
    std::cerr << "fovea serve: " << e.what() << "\n";
    return kRuntimeFailure;
  }
  if (sequencer) sequencer->start();
  std::cout << "fovea serve: listening on unix:" << unix_path.string() << "\n";
  if (!tcp_bound.empty()) std::cout << "fovea serve: listening on tcp:" << tcp_bound << "\n";
  std::cout << std::flush;
  signals.on_signal(*socket);
  int code = kOk;
  try {
    socket->run();
  } catch (const std::exception& e) {
    std::cerr << "fovea serve: " << e.what() << "\n";
    code = kRuntimeFailure;
  }
  signals.stop_waiting();  // it holds the socket, which goes next
  // Actuators first, whatever happens next (DESIGN §11): then the sources stop and waves drain.
  rt->estop("fovea serve is shutting down");
  socket.reset();  // clients closed, subscriptions ended, socket file and directory removed
  sequencer.reset();
  rt->stop();
  try {
    rt->wait();
  } catch (const std::exception& e) {
    std::cerr << "fovea serve: " << e.what() << "\n";
    code = kRuntimeFailure;
  }
  if (signals.signalled()) std::cerr << "fovea serve: stopped by signal " << signals.signalled() << "\n";
  return code;
}

}  // namespace

void add_serve(CLI::App& app, GlobalOptions& g) {
  auto a = std::make_shared<ServeArgs>();
  auto* cmd = app.add_subcommand("serve", "run a graph with a control socket (docs/control-protocol.md)");
  cmd->add_option("graph", a->graph, "graph file (JSON)")->required()->check(CLI::ExistingFile);
  a->graph_options.add_to(cmd);
  cmd->add_option("--socket", a->socket,
                  "Unix socket path (default: control.sock in a new 0700 directory fovea-<pid> under "
                  "$XDG_RUNTIME_DIR or /tmp)");
  cmd->add_option("--tcp", a->tcp, "also listen on TCP, loopback only (127.0.0.1:PORT, [::1]:PORT; PORT 0 = any)")
      ->type_name("HOST:PORT");
  cmd->add_option("--token-file", a->token_file, "file holding the token TCP clients send on hello")
      ->check(CLI::ExistingFile);
  cmd->add_option("--allow-dir", a->allow_dirs,
                  "a directory whose files requests may name, besides the graph's own (repeatable)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--max-request", a->max_request, "longest request line in bytes (longer: too_large)")
      ->check(CLI::Range(size_t{256}, size_t{1} << 30));
  cmd->add_option("--event-queue", a->event_queue, "events a client may have waiting before the oldest drop")
      ->check(CLI::Range(size_t{1}, size_t{1} << 24));
  cmd->add_option("--threads", a->threads, "worker threads (0 = all cores)")->check(CLI::Range(0, 256));
  cmd->add_flag("--deterministic", a->deterministic, "virtual clock, one wave at a time");
  cmd->add_option("--skills", a->skills_dir, "skill declarations (skills/): skill.* operations on the served graph")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--tasknets", a->tasknets, "task nets (.rap, repeatable; needs --skills): agenda.* operations")
      ->check(CLI::ExistingFile)
      ->needs("--skills");
  cmd->callback([a, &g] { throw ExitWith{serve(*a, g)}; });
}

}  // namespace fovea::cli
