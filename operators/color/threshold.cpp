#include "operators/color/threshold.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/core/hal/intrin.hpp>

namespace fovea::ops {

namespace {

constexpr uint32_t kOne = 65536;  // NCC bounds are multiples of 1/65536

uint32_t scaled(double bound) { return static_cast<uint32_t>(std::lround(bound * kOne)); }

// The scalar reference: the inequalities of the header in 64-bit integers, no division.
bool has_color(const ColorTest& t, uint32_t R, uint32_t G, uint32_t B) {
  const uint32_t S = R + G + B;
  if (S < t.s_lo || S > t.s_hi) return false;
  if (!t.ncc)
    return R >= t.lo[0] && R <= t.hi[0] && G >= t.lo[1] && G <= t.hi[1] && B >= t.lo[2] && B <= t.hi[2];
  const uint64_t r = uint64_t{kOne} * R, g = uint64_t{kOne} * G;
  return r >= uint64_t{t.r_lo} * S && r <= uint64_t{t.r_hi} * S && g >= uint64_t{t.g_lo} * S &&
         g <= uint64_t{t.g_hi} * S;
}

void scalar_run(const uint8_t* bgr, int x0, int x1, const std::vector<ColorTest>& tests, uint8_t* const* out) {
  for (int x = x0; x < x1; ++x) {
    const uint8_t* p = bgr + 3 * x;
    for (size_t c = 0; c < tests.size(); ++c) out[c][x] = has_color(tests[c], p[2], p[1], p[0]) ? 255 : 0;
  }
}

#if CV_SIMD
// A test with its bounds broadcast. Absent bounds are skipped (the loop-invariant branches
// predict perfectly); each present one costs a compare and an or per 8 pixels, plus a high
// multiply for NCC bounds.
struct VectorTest {
  const ColorTest* t;
  bool r_lo, r_hi, g_lo, g_hi, s_lo, s_hi;
  cv::v_uint16 c_rlo, k_rhi, c_glo, k_ghi;  // 65536 − lower bound, upper bound
  cv::v_int16 slo, shi, lo[3], hi[3];

  explicit VectorTest(const ColorTest& test) : t(&test) {
    using namespace cv;
    r_lo = t->ncc && t->r_lo > 0, r_hi = t->ncc && t->r_hi < kOne;
    g_lo = t->ncc && t->g_lo > 0, g_hi = t->ncc && t->g_hi < kOne;
    s_lo = t->s_lo > 0, s_hi = t->s_hi < 765;
    auto u16 = [](uint32_t v) { return vx_setall_u16(static_cast<uint16_t>(std::min<uint32_t>(v, 65535))); };
    c_rlo = u16(kOne - std::min(t->r_lo, kOne)), k_rhi = u16(t->r_hi);
    c_glo = u16(kOne - std::min(t->g_lo, kOne)), k_ghi = u16(t->g_hi);
    slo = vx_setall_s16(static_cast<short>(t->s_lo)), shi = vx_setall_s16(static_cast<short>(t->s_hi));
    for (int i = 0; i < 3; ++i) lo[i] = vx_setall_s16(t->lo[i]), hi[i] = vx_setall_s16(t->hi[i]);
  }

  // All ones in the lanes that fail the test. Every value fits in int16 (S ≤ 765), so signed
  // compares (one SSE2 instruction each) are exact.
  cv::v_int16 fails(const cv::v_uint16& R, const cv::v_uint16& G, const cv::v_uint16& B,
                    const cv::v_uint16& S) const {
    using namespace cv;
    const v_int16 s = v_reinterpret_as_s16(S);
    v_int16 f = vx_setzero_s16();
    if (s_lo) f = f | (s < slo);
    if (s_hi) f = f | (s > shi);
    if (!t->ncc) {
      const v_int16 c[3] = {v_reinterpret_as_s16(R), v_reinterpret_as_s16(G), v_reinterpret_as_s16(B)};
      for (int i = 0; i < 3; ++i) f = f | (c[i] < lo[i]) | (c[i] > hi[i]);
      return f;
    }
    // r ≥ lo ⇔ S − R ≤ ⌊(65536 − k)·S / 65536⌋; r ≤ hi ⇔ R ≤ ⌊k·S / 65536⌋.
    if (r_lo) f = f | (v_reinterpret_as_s16(S - R) > v_reinterpret_as_s16(v_mul_hi(c_rlo, S)));
    if (r_hi) f = f | (v_reinterpret_as_s16(R) > v_reinterpret_as_s16(v_mul_hi(k_rhi, S)));
    if (g_lo) f = f | (v_reinterpret_as_s16(S - G) > v_reinterpret_as_s16(v_mul_hi(c_glo, S)));
    if (g_hi) f = f | (v_reinterpret_as_s16(G) > v_reinterpret_as_s16(v_mul_hi(k_ghi, S)));
    return f;
  }
};

// Pixels [0, n) of a run, whole vectors only; returns where the scalar tail starts.
int vector_run(const uint8_t* bgr, int n, const std::vector<VectorTest>& tests, uint8_t* const* out) {
  using namespace cv;
  constexpr int kLanes = v_uint8::nlanes;
  int x = 0;
  for (; x + kLanes <= n; x += kLanes) {
    v_uint8 b8, g8, r8;
    v_load_deinterleave(bgr + 3 * x, b8, g8, r8);
    v_uint16 b[2], g[2], r[2];
    v_expand(b8, b[0], b[1]);
    v_expand(g8, g[0], g[1]);
    v_expand(r8, r[0], r[1]);
    const v_uint16 s0 = b[0] + g[0] + r[0], s1 = b[1] + g[1] + r[1];
    for (size_t c = 0; c < tests.size(); ++c) {
      // Signed pack keeps −1 (fail) as 0xFF and 0 as 0; the mask is its complement.
      const v_int8 f = v_pack(tests[c].fails(r[0], g[0], b[0], s0), tests[c].fails(r[1], g[1], b[1], s1));
      v_store(out[c] + x, ~v_reinterpret_as_u8(f));
    }
  }
  return x;
}
#endif

}  // namespace

ColorTest compile_color(const ColorRule& rule) {
  ColorTest t;
  t.ncc = rule.space == ColorRule::Space::ncc;
  t.r_lo = scaled(rule.r[0]), t.r_hi = scaled(rule.r[1]);
  t.g_lo = scaled(rule.g[0]), t.g_hi = scaled(rule.g[1]);
  const std::array<int, 2>* ch[3] = {&rule.red, &rule.green, &rule.blue};
  for (int i = 0; i < 3; ++i) t.lo[i] = static_cast<uint8_t>((*ch[i])[0]), t.hi[i] = static_cast<uint8_t>((*ch[i])[1]);
  t.s_lo = static_cast<uint16_t>(rule.intensity[0]), t.s_hi = static_cast<uint16_t>(rule.intensity[1]);
  return t;
}

void threshold_colors(const cv::Mat& bgr, const std::vector<ColorTest>& tests, std::vector<cv::Mat>& masks,
                      bool vectorized) {
  CV_Assert(bgr.type() == CV_8UC3);
  masks.resize(tests.size());
  for (auto& m : masks) m.create(bgr.size(), CV_8UC1);
  // A continuous frame is one long run: fewer scalar tails.
  const bool one_run = bgr.isContinuous();
  const int rows = one_run ? 1 : bgr.rows, width = one_run ? bgr.cols * bgr.rows : bgr.cols;
  std::vector<uint8_t*> out(tests.size());
#if CV_SIMD
  std::vector<VectorTest> vtests;
  if (vectorized)
    for (const auto& t : tests) vtests.emplace_back(t);
#endif
  for (int y = 0; y < rows; ++y) {
    for (size_t c = 0; c < tests.size(); ++c) out[c] = masks[c].ptr<uint8_t>(y);
    const uint8_t* row = bgr.ptr<uint8_t>(y);
    int x = 0;
#if CV_SIMD
    if (vectorized) x = vector_run(row, width, vtests, out.data());
#endif
    scalar_run(row, x, width, tests, out.data());
  }
}

NodeSpec ColorThreshold::spec() {
  return SpecBuilder("color.threshold", "Segments named colours of the colour table: one 0/255 mask per colour.")
      .input(kImage, "image", InputMode::trigger, "BGR8 frame")
      .output(kMasks, "masks", "one mask per requested colour, named after it")
      .param({"colors", ParamType::string_list, json::array({kNoColor}), {}, {}, {},
              "colour names of the table; \"nocolor\" = every colour", false})
      .path("table", "graphs/models/colors.json", "colour table (docs/object-recognition.md)");
}

namespace {

// The default table path stays relative: look for it beside the graph and in each parent folder.
std::filesystem::path find_table(const std::string& value, const std::filesystem::path& graph_dir) {
  std::filesystem::path p(value);
  if (p.is_absolute()) return p;
  std::error_code ec;
  for (auto dir = std::filesystem::absolute(graph_dir.empty() ? "." : graph_dir, ec);; dir = dir.parent_path()) {
    if (std::filesystem::exists(dir / p, ec)) return dir / p;
    if (dir == dir.parent_path()) break;
  }
  return p;
}

}  // namespace

void ColorThreshold::configure(const Params& p) {
  ColorTable table;
  const std::filesystem::path file = find_table(p.get<std::string>("table"), env().graph_dir);
  Diagnostics errors = load_color_table(file, table);
  std::vector<ColorRule> rules;
  if (errors.empty()) rules = select_colors(table, p.get<std::vector<std::string>>("colors"), "colors", errors);
  if (!errors.empty()) {
    std::string all = "color.threshold: cannot use the colour table " + file.string();
    for (const auto& e : errors) all += "\n  " + format(e);
    throw ConfigError(all);
  }
  names_.clear();
  tests_.clear();
  for (const auto& r : rules) names_.push_back(r.name), tests_.push_back(compile_color(r));
}

void ColorThreshold::process(Context& ctx) {
  const cv::Mat* in = ctx.in(kImage);
  if (!in) return;
  if (in->type() != CV_8UC3)
    throw std::runtime_error("color.threshold expects a BGR8 image, got type " + std::to_string(in->type()));
  std::vector<cv::Mat> masks;
  threshold_colors(*in, tests_, masks);
  Masks out;
  out.reserve(masks.size());
  for (size_t i = 0; i < masks.size(); ++i) out.push_back({names_[i], std::move(masks[i])});
  ctx.out(kMasks, std::move(out));
}

}  // namespace fovea::ops
