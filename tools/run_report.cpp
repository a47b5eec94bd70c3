#include "tools/run_report.hpp"

#include <cstdio>
#include <fstream>
#include <iomanip>

namespace fovea::cli {

Progress::Progress(Runtime& rt, bool enabled)
    : rt_(rt), enabled_(enabled), start_(std::chrono::steady_clock::now()), last_(start_) {
  if (!enabled_) return;
  rt_.on_wave([this](const WaveMeta&) {
    auto now = std::chrono::steady_clock::now();
    if (now - last_ < std::chrono::milliseconds(250)) return;
    last_ = now;
    double s = std::chrono::duration<double>(now - start_).count();
    auto frames = rt_.waves_completed();
    std::fprintf(stderr, "\r\033[Kframes %lld  %.1f fps  drops %lld  %.1f s", static_cast<long long>(frames),
                 s > 0 ? static_cast<double>(frames) / s : 0.0, static_cast<long long>(rt_.drops()), s);
    printed_ = true;
  });
}

void Progress::finish() {
  if (enabled_ && printed_) std::fprintf(stderr, "\r\033[K");
}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void print_summary(std::ostream& out, Runtime& rt, double seconds) {
  auto waves = rt.waves_completed();
  out << "fovea: " << waves << " waves in " << std::fixed << std::setprecision(2) << seconds << " s ("
      << std::setprecision(1) << (seconds > 0 ? static_cast<double>(waves) / seconds : 0.0) << " waves/s), "
      << rt.drops() << " dropped\n";
  out << "  " << std::left << std::setw(18) << "node" << std::setw(20) << "type" << std::right << std::setw(8)
      << "calls" << std::setw(7) << "skips" << std::setw(7) << "errors" << std::setw(7) << "drops" << std::setw(10)
      << "mean ms" << std::setw(10) << "p99 ms" << "\n";
  for (const auto& s : rt.stats()) {
    out << "  " << std::left << std::setw(18) << s.node << std::setw(20) << s.type << std::right << std::setw(8)
        << s.calls << std::setw(7) << s.skips << std::setw(7) << s.errors << std::setw(7) << s.drops
        << std::setw(10) << std::setprecision(3) << s.mean_ms << std::setw(10) << s.p99_ms << "\n";
  }
}

void write_stats_json(const std::string& path, Runtime& rt, double seconds) {
  json j = {{"seconds", seconds}, {"waves", rt.waves_completed()}, {"drops", rt.drops()}, {"nodes", json::array()}};
  for (const auto& s : rt.stats()) j["nodes"].push_back(s.to_json());
  std::ofstream(path) << j.dump(2) << "\n";
}

}  // namespace fovea::cli
