#pragma once
// Per-node statistics: calls, mean and p99 time of process(), drops (DESIGN §5).

#include <array>
#include <atomic>
#include <cstdint>
#include <mutex>
#include <string>

#include "engine/packet.hpp"

namespace fovea {

struct NodeStats {
  std::string node;
  std::string type;
  std::string state;
  int64_t calls = 0;
  int64_t skips = 0;   // waves the node sat out (an empty trigger input)
  int64_t errors = 0;
  int64_t drops = 0;   // live sources
  double mean_ms = 0;
  double p99_ms = 0;
  json to_json() const;
};

// A log-scale histogram of durations: constant memory, lock-free recording, p99 to within ~4 %.
class DurationHistogram {
 public:
  void record(double seconds);
  int64_t count() const;
  double mean() const;               // seconds
  double quantile(double q) const;   // seconds
  void reset();

 private:
  static constexpr int kBuckets = 256;  // 2^(i/8) ns: 1 ns … ~4.3 s
  std::array<std::atomic<int64_t>, kBuckets> buckets_{};
  std::atomic<int64_t> count_{0};
  std::atomic<int64_t> total_ns_{0};
};

}  // namespace fovea
