#include "operators/color/threshold.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <opencv2/core/utility.hpp>

#include "operators/color/threshold_kernel.hpp"

namespace fovea::ops {

namespace {

constexpr uint32_t kOne = 65536;  // NCC bounds are multiples of 1/65536

uint32_t scaled(double bound) { return static_cast<uint32_t>(std::lround(bound * kOne)); }

// The scalar reference: the inequalities of the header in 64-bit integers, no division.
bool has_color(const ColorTest& t, uint32_t R, uint32_t G, uint32_t B) {
  const uint32_t S = R + G + B;
  if (S < t.s_lo || S > t.s_hi) return false;
  if (!t.ncc) return R >= t.lo[0] && R <= t.hi[0] && G >= t.lo[1] && G <= t.hi[1] && B >= t.lo[2] && B <= t.hi[2];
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

// The bounds of a test in the vector kernels' form: absent bounds flagged off.
VectorBounds vector_bounds(const ColorTest& t) {
  VectorBounds v;
  v.ncc = t.ncc;
  v.s_lo = t.s_lo > 0, v.s_hi = t.s_hi < 765;
  v.slo = t.s_lo, v.shi = t.s_hi;
  v.r_lo = t.ncc && t.r_lo > 0, v.r_hi = t.ncc && t.r_hi < kOne;
  v.g_lo = t.ncc && t.g_lo > 0, v.g_hi = t.ncc && t.g_hi < kOne;
  auto u16 = [](uint32_t x) { return static_cast<uint16_t>(std::min<uint32_t>(x, 65535)); };
  v.c_rlo = u16(kOne - std::min(t.r_lo, kOne)), v.k_rhi = u16(t.r_hi);
  v.c_glo = u16(kOne - std::min(t.g_lo, kOne)), v.k_ghi = u16(t.g_hi);
  for (int i = 0; i < 3; ++i) {
    v.ch_lo[i] = !t.ncc && t.lo[i] > 0, v.ch_hi[i] = !t.ncc && t.hi[i] < 255;
    v.lo[i] = t.lo[i], v.hi[i] = t.hi[i];
  }
  return v;
}

bool supported(ThresholdPath path) {
  switch (path) {
    case ThresholdPath::scalar: return true;
    case ThresholdPath::baseline: return CV_SIMD != 0;
    case ThresholdPath::avx2: return threshold_avx2_compiled() && cv::checkHardwareSupport(CV_CPU_AVX2);
    case ThresholdPath::avx512: return threshold_avx512_compiled() && cv::checkHardwareSupport(CV_CPU_AVX512_SKX);
    case ThresholdPath::avx512_vbmi:
      return threshold_avx512_vbmi_compiled() && cv::checkHardwareSupport(CV_CPU_AVX512_SKX) &&
             cv::checkHardwareSupport(CV_CPU_AVX_512VBMI);
    case ThresholdPath::best: return true;
  }
  return false;
}

ThresholdPath best_path() {
  static const ThresholdPath best = threshold_paths().back();
  return best;
}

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

std::vector<ThresholdPath> threshold_paths() {
  std::vector<ThresholdPath> out;
  for (auto p : {ThresholdPath::scalar, ThresholdPath::baseline, ThresholdPath::avx2, ThresholdPath::avx512,
                 ThresholdPath::avx512_vbmi})
    if (supported(p)) out.push_back(p);
  return out;
}

const char* path_name(ThresholdPath path) {
  switch (path) {
    case ThresholdPath::scalar: return "scalar";
    case ThresholdPath::baseline: return "baseline";
    case ThresholdPath::avx2: return "avx2";
    case ThresholdPath::avx512: return "avx512";
    case ThresholdPath::avx512_vbmi: return "avx512_vbmi";
    case ThresholdPath::best: return "best";
  }
  return "?";
}

int threshold_vectors_baseline(const uint8_t* bgr, int n, const VectorBounds* tests, size_t count,
                               uint8_t* const* out) {
  return threshold_kernel(bgr, n, tests, count, out);
}

void threshold_colors(const cv::Mat& bgr, const std::vector<ColorTest>& tests, std::vector<cv::Mat>& masks,
                      ThresholdPath path) {
  CV_Assert(bgr.type() == CV_8UC3);
  if (path == ThresholdPath::best) path = best_path();
  if (!supported(path))
    throw std::invalid_argument(std::string("threshold_colors: this processor cannot run the ") + path_name(path) +
                                " path");
  masks.resize(tests.size());
  for (auto& m : masks) m.create(bgr.size(), CV_8UC1);
  // A continuous frame is one long run: fewer scalar tails.
  const bool one_run = bgr.isContinuous();
  const int rows = one_run ? 1 : bgr.rows, width = one_run ? bgr.cols * bgr.rows : bgr.cols;
  std::vector<uint8_t*> out(tests.size());
  std::vector<VectorBounds> bounds;
  for (const auto& t : tests) bounds.push_back(vector_bounds(t));
  using Kernel = int (*)(const uint8_t*, int, const VectorBounds*, size_t, uint8_t* const*);
  // The requested width first, then the narrower ones on what is left of the row.
  std::vector<Kernel> kernels;
  if (path == ThresholdPath::avx512_vbmi) kernels.push_back(threshold_vectors_avx512_vbmi);
  if (path == ThresholdPath::avx512) kernels.push_back(threshold_vectors_avx512);
  if (path == ThresholdPath::avx512_vbmi || path == ThresholdPath::avx512 || path == ThresholdPath::avx2)
    kernels.push_back(threshold_vectors_avx2);
  if (path != ThresholdPath::scalar) kernels.push_back(threshold_vectors_baseline);
  for (int y = 0; y < rows; ++y) {
    const uint8_t* row = bgr.ptr<uint8_t>(y);
    int x = 0;
    for (const Kernel k : kernels) {
      for (size_t c = 0; c < tests.size(); ++c) out[c] = masks[c].ptr<uint8_t>(y) + x;
      x += k(row + 3 * x, width - x, bounds.data(), bounds.size(), out.data());
    }
    for (size_t c = 0; c < tests.size(); ++c) out[c] = masks[c].ptr<uint8_t>(y);
    scalar_run(row, x, width, tests, out.data());
  }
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

// The requested colours' rules from the table; problems in the table carry its file, unknown
// names the parameter's pointer.
std::vector<ColorRule> requested_rules(const json& params, const std::filesystem::path& file, Diagnostics& errors) {
  ColorTable table;
  errors = load_color_table(file, table);
  if (!errors.empty()) return {};
  return select_colors(table, params.at("colors").get<std::vector<std::string>>(), "/params/colors", errors);
}

Diagnostics check_colors(const json& params, const std::filesystem::path& graph_dir) {
  Diagnostics errors;
  requested_rules(params, find_table(params.at("table").get<std::string>(), graph_dir), errors);
  return errors;
}

}  // namespace

NodeSpec ColorThreshold::spec() {
  return SpecBuilder("color.threshold", "Segments named colours of the colour table: one 0/255 mask per colour.")
      .input(kImage, "image", InputMode::trigger, "BGR8 frame")
      .output(kMasks, "masks", "one mask per requested colour, named after it")
      .param({"colors",
              ParamType::string_list,
              json::array({kNoColor}),
              {},
              {},
              {},
              "colour names of the table; \"nocolor\" = every colour",
              false})
      .path("table", "graphs/models/colors.json", "colour table (docs/object-recognition.md)")
      .check(check_colors);
}

void ColorThreshold::configure(const Params& p) {
  const std::filesystem::path file = find_table(p.get<std::string>("table"), env().graph_dir);
  Diagnostics errors;
  const std::vector<ColorRule> rules = requested_rules(p.all(), file, errors);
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
