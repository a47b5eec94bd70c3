#include "operators/blob/run_components.hpp"

#include <algorithm>

#include <opencv2/core/hal/intrin.hpp>

namespace fovea::ops {

namespace {

struct Run {
  int s, e, label;  // pixels [s, e) of a row
};

// Bit i of the result: pixel xb + i of the row is non-zero; pixels past `width` read as zero.
uint64_t nonzero_bits(const uint8_t* row, int xb, int width) {
  uint64_t bits = 0;
  int i = 0;
#if CV_SIMD128
  const cv::v_uint8x16 zero = cv::v_setzero_u8();
  for (; i + 16 <= 64 && xb + i + 16 <= width; i += 16) {
    const auto z = static_cast<uint64_t>(static_cast<uint32_t>(cv::v_signmask(cv::v_load(row + xb + i) == zero)));
    bits |= (~z & 0xFFFFu) << i;
  }
#endif
  for (; i < 64 && xb + i < width; ++i) bits |= uint64_t{row[xb + i] != 0} << i;
  return bits;
}

// The runs of one row, in order.
void row_runs(const uint8_t* row, int width, std::vector<Run>& runs) {
  runs.clear();
  bool inside = false;
  int start = 0;
  for (int xb = 0; xb < width; xb += 64) {
    const uint64_t nz = nonzero_bits(row, xb, width);
    // Set bits of w mark where the state flips next: the next non-zero pixel outside a run, the
    // next zero one inside (past the row's end every pixel reads as zero, which ends a run there).
    uint64_t w = inside ? ~nz : nz;
    while (w != 0) {
      const int t = __builtin_ctzll(w);
      if (inside) runs.push_back({start, xb + t, -1});
      else start = xb + t;
      inside = !inside;
      w = ~w & (~uint64_t{0} << t);
    }
  }
  if (inside) runs.push_back({start, width, -1});
}

int find(std::vector<int>& parent, int l) {
  while (parent[static_cast<size_t>(l)] != l) {
    int& p = parent[static_cast<size_t>(l)];
    p = parent[static_cast<size_t>(p)];  // path halving
    l = p;
  }
  return l;
}

// Joins two labels' sets; the smaller label stays the root.
void unite(std::vector<int>& parent, int a, int b) {
  a = find(parent, a), b = find(parent, b);
  if (a == b) return;
  if (a > b) std::swap(a, b);
  parent[static_cast<size_t>(b)] = a;
}

void add(RunComponent& c, const RunComponent& d) {
  c.n += d.n, c.sx += d.sx, c.sy += d.sy, c.sxx += d.sxx, c.sxy += d.sxy, c.syy += d.syy;
  c.x0 = std::min(c.x0, d.x0), c.x1 = std::max(c.x1, d.x1), c.y0 = std::min(c.y0, d.y0), c.y1 = std::max(c.y1, d.y1);
}

// Σ_{x=0}^{m} x² (0 for m = −1).
int64_t squares_to(int64_t m) { return m * (m + 1) * (2 * m + 1) / 6; }

}  // namespace

void run_components(const cv::Mat& mask, int connectivity, std::vector<RunComponent>& out,
                    std::vector<ComponentRun>* runs) {
  CV_Assert(mask.type() == CV_8UC1 && (connectivity == 4 || connectivity == 8));
  out.clear();
  if (runs) runs->clear();
  // Runs [ps, pe) above and [s, e) here touch when ps < e + d and pe + d > s.
  const int d = connectivity == 8 ? 1 : 0;
  std::vector<Run> prev, cur;
  std::vector<int> parent;
  std::vector<RunComponent> acc;  // per provisional label
  for (int y = 0; y < mask.rows; ++y) {
    row_runs(mask.ptr<uint8_t>(y), mask.cols, cur);
    size_t j = 0;
    for (Run& r : cur) {
      while (j < prev.size() && prev[j].e + d <= r.s) ++j;
      // prev[j] may touch the next run too, so j stays.
      for (size_t k = j; k < prev.size() && prev[k].s < r.e + d; ++k) {
        if (r.label < 0) r.label = prev[k].label;
        else unite(parent, r.label, prev[k].label);
      }
      if (r.label < 0) {
        r.label = static_cast<int>(parent.size());
        parent.push_back(r.label);
        acc.push_back({0, 0, 0, 0, 0, 0, r.s, y, r.e, y + 1});
      }
      if (runs) runs->push_back({y, r.s, r.e, r.label});  // provisional label, resolved below
      RunComponent& c = acc[static_cast<size_t>(r.label)];
      const int64_t n = r.e - r.s, sx = (int64_t{r.s} + r.e - 1) * n / 2, yy = y;
      c.n += n, c.sx += sx, c.sy += yy * n, c.sxx += squares_to(r.e - 1) - squares_to(r.s - 1);
      c.sxy += yy * sx, c.syy += yy * yy * n;
      c.x0 = std::min(c.x0, r.s), c.x1 = std::max(c.x1, r.e), c.y1 = y + 1;
    }
    std::swap(prev, cur);
  }
  // Roots are the smallest label of their set, so every other label's root comes before it.
  for (size_t l = 0; l < parent.size(); ++l) {
    const auto root = static_cast<size_t>(find(parent, static_cast<int>(l)));
    if (root != l) add(acc[root], acc[l]);
  }
  std::vector<int> index(runs ? parent.size() : 0, -1);  // provisional label of a root → out
  for (size_t l = 0; l < parent.size(); ++l)
    if (parent[l] == static_cast<int>(l)) {
      if (runs) index[l] = static_cast<int>(out.size());
      out.push_back(acc[l]);
    }
  if (runs)
    for (ComponentRun& r : *runs) r.component = index[static_cast<size_t>(find(parent, r.component))];
}

}  // namespace fovea::ops
