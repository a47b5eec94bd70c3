// bench_control — `param.get` round trips over the control socket (issue 3, DESIGN §8), one
// client and 8, beside the same operation in process, in the same run.
//
// One engine serves the whole run: a 640×480 camera at 30 Hz → gray (color.convert) → open
// (morph.filter, 5×5) → sink, with a ControlServer on a private Unix socket (ControlSocket,
// default path: a fresh 0700 directory) whose poll loop runs on its own thread, as in
// `fovea serve`. Every request asks {"op": "param.get", "args": {"node": "open", "param": "size"}}.
//
//   BM_RuntimeParam  Runtime::param("open", "size"): the engine's part
//   BM_Handler       ControlServer::handle_line on the request line: + JSON parse, dispatch, reply
//   BM_Socket        ControlClient::request over the Unix socket: + client encode/decode, two
//                    socket hops and the server's poll loop (clients in this process, one thread
//                    and one connection each)
//
// threads:1 / threads:8 are the callers (one client, 8 clients), each calling back to back.
// items_per_second is requests/s over all callers; p50_us / p99_us are round-trip latencies of
// every call (steady_clock around each; the two clock reads are included). Target (issue 3):
// over the socket ≥ 20,000 req/s and p99 ≤ 0.5 ms.

#include <opencv2/core.hpp>

#include <chrono>
#include <filesystem>
#include <mutex>
#include <string>
#include <vector>

#include "engine/control_client.hpp"
#include "engine/registry.hpp"
#include "engine/runtime.hpp"
#include "operators/register.hpp"
#include "tests/bench/bench_support.hpp"

namespace fovea::bench {
namespace {

constexpr int kMaxCallers = 8;
const char* const kRequest = R"({"id":1,"op":"param.get","args":{"node":"open","param":"size"}})";

// bench.discard — a sink that drops its input.
class Discard final : public Node {
 public:
  static constexpr In<cv::Mat> kIn{0};
  static NodeSpec spec() {
    return SpecBuilder("bench.discard", "Drops its input.").input(kIn, "image", InputMode::trigger, "any image");
  }
  void process(Context&) override {}
};

const Registry& control_registry() {
  static const Registry registry = [] {
    Registry r;
    register_builtin_operators(r);
    r.add<LoopingCamera>();
    r.add<Discard>();
    return r;
  }();
  return registry;
}

json served_graph() {
  return {{"fovea", 1},
          {"name", "control-bench"},
          {"nodes",
           {{"camera", {{"type", "bench.camera"}, {"params", {{"period", 1.0 / 30}}}}},
            {"gray", {{"type", "color.convert"}, {"params", {{"to", "gray"}}}}},
            {"open", {{"type", "morph.filter"}, {"params", {{"op", "open"}, {"size", 5}}}}},
            {"sink", {{"type", "bench.discard"}}}}},
          {"edges", json::array({edge("camera.image", "gray.image"), edge("gray.image", "open.image"),
                                 edge("open.image", "sink.image")})}};
}

// The engine and its control socket, as `fovea serve` runs them.
struct Served {
  std::unique_ptr<Runtime> runtime;
  std::unique_ptr<ServedSocket> socket;

  Served() {
    cv::setNumThreads(1);
    RunOptions o;
    o.threads = 2;
    o.keep_alive = true;
    runtime = std::make_unique<Runtime>(control_registry(), graph_or_throw(served_graph(), control_registry()), o);
    socket = std::make_unique<ServedSocket>(*runtime, control_registry());
    runtime->start();
  }
  ~Served() {
    socket.reset();
    runtime->stop();
    runtime->wait();
  }
};

std::mutex g_served_mu;
std::unique_ptr<Served> g_served;

Served& served() {
  std::lock_guard lock(g_served_mu);
  if (!g_served) g_served = std::make_unique<Served>();
  return *g_served;
}

// Round-trip times of each caller's calls (seconds), one vector per benchmark thread. Each thread
// writes only its own inside the timed loop; thread 0 reads all after it (Google Benchmark holds
// every thread at a barrier when the loop ends).
std::vector<double> g_samples[kMaxCallers];

template <class Call>
void round_trips(benchmark::State& state, Call&& call) {
  auto& mine = g_samples[state.thread_index()];
  mine.clear();
  for (auto _ : state) {
    auto t0 = std::chrono::steady_clock::now();
    bool ok = call();
    auto t1 = std::chrono::steady_clock::now();
    if (!ok) {
      state.SkipWithError("param.get did not return 5");
      break;
    }
    mine.push_back(std::chrono::duration<double>(t1 - t0).count());
  }
  state.SetItemsProcessed(state.iterations());
  if (state.thread_index() != 0) return;
  std::vector<double> all;
  for (int t = 0; t < state.threads(); ++t) all.insert(all.end(), g_samples[t].begin(), g_samples[t].end());
  state.counters["p50_us"] = quantile(all, 0.5) * 1e6;
  state.counters["p99_us"] = quantile(all, 0.99) * 1e6;
}

void BM_RuntimeParam(benchmark::State& state) {
  Runtime& rt = *served().runtime;
  round_trips(state, [&] {
    auto v = rt.param("open", "size");
    return v && *v == 5;
  });
}

void BM_Handler(benchmark::State& state) {
  Served& s = served();
  auto session = s.socket->server().open_session("bench", false, {});
  const std::string expected = s.socket->server().handle_line(kRequest, *session);
  if (expected.find("\"ok\":true") == std::string::npos) state.SkipWithError(("param.get failed: " + expected).c_str());
  round_trips(state, [&] { return s.socket->server().handle_line(kRequest, *session) == expected; });
  s.socket->server().close_session(*session);
}

void BM_Socket(benchmark::State& state) {
  Served& s = served();
  auto client = control::ControlClient::connect_unix(s.socket->path());
  const json args = {{"node", "open"}, {"param", "size"}};
  round_trips(state, [&] {
    json reply = client.request("param.get", args);
    return reply.value("ok", false) && reply["result"].value("value", json()) == 5;
  });
}

BENCHMARK(BM_RuntimeParam)->Threads(1)->Threads(kMaxCallers)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Handler)->Threads(1)->Threads(kMaxCallers)->UseRealTime()->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_Socket)->Threads(1)->Threads(kMaxCallers)->UseRealTime()->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace fovea::bench

int main(int argc, char** argv) {
  int rc = fovea::bench::bench_main(argc, argv);
  fovea::bench::g_served.reset();  // before static destructors: the engine's threads end here
  return rc;
}
