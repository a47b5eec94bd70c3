#include "engine/stats.hpp"

#include <cmath>

namespace fovea {

json NodeStats::to_json() const {
  return {{"node", node}, {"type", type}, {"state", state}, {"calls", calls}, {"skips", skips},
          {"errors", errors}, {"drops", drops}, {"mean_ms", mean_ms}, {"p99_ms", p99_ms}};
}

void DurationHistogram::record(double seconds) {
  double ns = seconds * 1e9;
  int b = ns <= 1 ? 0 : static_cast<int>(std::log2(ns) * 8);
  if (b >= kBuckets) b = kBuckets - 1;
  buckets_[static_cast<size_t>(b)].fetch_add(1, std::memory_order_relaxed);
  count_.fetch_add(1, std::memory_order_relaxed);
  total_ns_.fetch_add(static_cast<int64_t>(ns), std::memory_order_relaxed);
}

int64_t DurationHistogram::count() const { return count_.load(std::memory_order_relaxed); }

double DurationHistogram::mean() const {
  int64_t n = count();
  return n ? static_cast<double>(total_ns_.load(std::memory_order_relaxed)) / static_cast<double>(n) * 1e-9 : 0;
}

double DurationHistogram::quantile(double q) const {
  int64_t n = count();
  if (n == 0) return 0;
  auto target = static_cast<int64_t>(std::ceil(q * static_cast<double>(n)));
  int64_t seen = 0;
  for (int i = 0; i < kBuckets; ++i) {
    seen += buckets_[static_cast<size_t>(i)].load(std::memory_order_relaxed);
    if (seen >= target) return std::exp2((i + 1) / 8.0) * 1e-9;  // bucket's upper edge
  }
  return std::exp2(kBuckets / 8.0) * 1e-9;
}

void DurationHistogram::reset() {
  for (auto& b : buckets_) b.store(0, std::memory_order_relaxed);
  count_.store(0);
  total_ns_.store(0);
}

}  // namespace fovea
