#include "engine/stats.hpp"

#include <cmath>

namespace fovea {

json NodeStats::to_json() const {
  return {{"node", node}, {"type", type}, {"state", state}, {"calls", calls}, {"skips", skips},
          {"errors", errors}, {"drops", drops}, {"mean_ms", mean_ms}, {"p99_ms", p99_ms}};
}

// Bucket floor(8 log2 ns) without log2(): the exponent from frexp, the eighth from a table of
// 2^(k/8). Single writer (one process() of a node at a time): relaxed load + store, no RMW.
void DurationHistogram::record(double seconds) {
  static constexpr double kEighths[8] = {1.0, 1.0905077326652577, 1.189207115002721, 1.2968395546510096,
                                         1.4142135623730951, 1.5422108254079407, 1.681792830507429, 1.8340080864093424};
  double ns = seconds * 1e9;
  int b = 0;
  if (ns > 1) {
    int e = 0;
    double m = std::frexp(ns, &e) * 2;  // ns = m · 2^(e-1), m in [1, 2)
    int k = 7;
    while (k > 0 && m < kEighths[k]) --k;
    b = (e - 1) * 8 + k;
  }
  if (b >= kBuckets) b = kBuckets - 1;
  auto bump = [](std::atomic<int64_t>& a, int64_t d) { a.store(a.load(std::memory_order_relaxed) + d, std::memory_order_relaxed); };
  bump(buckets_[static_cast<size_t>(b)], 1);
  bump(count_, 1);
  bump(total_ns_, static_cast<int64_t>(ns));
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
