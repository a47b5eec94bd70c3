// color.threshold: a swatch per colour of the shipped table lands in its own mask only; NCC
// entries ignore intensity where RGB entries do not; white and black by their intensity
// condition; the vector path equals the scalar reference bit for bit (random frames and tests,
// R+G+B = 0, saturated pixels, widths that are no multiple of the vector width, ROIs); the
// integer test means the fractions it stands for.

#include <algorithm>
#include <fstream>
#include <iostream>
#include <random>

#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>

#include "operator_test_support.hpp"
#include "operators/color/threshold.hpp"

namespace fovea::testing {
namespace {

using ops::ColorTest;

const std::string kTable = FOVEA_SOURCE_DIR "/graphs/models/colors.json";

struct Swatch {
  const char* color;
  int r, g, b;
};
// Representative pixels: the simulator's named colours where it has them (hw/sim/scenario.cpp).
const Swatch kSwatches[] = {
    {"red", 210, 30, 30},         {"green", 40, 170, 60},         {"blue", 35, 70, 200},
    {"yellow", 235, 210, 40},     {"brown", 90, 60, 35},          {"orange", 240, 130, 30},
    {"pink", 240, 150, 170},      {"lightgreen", 150, 230, 140},  {"white", 235, 235, 235},
    {"black", 25, 25, 25},        {"lightorange", 250, 190, 120}, {"turquoise", 40, 190, 200},
    {"lightblue", 110, 150, 220},
};

// A one-row frame of BGR pixels.
cv::Mat row_of(const std::vector<cv::Vec3b>& px) {
  cv::Mat m(1, static_cast<int>(px.size()), CV_8UC3);
  for (size_t i = 0; i < px.size(); ++i) m.at<cv::Vec3b>(0, static_cast<int>(i)) = px[i];
  return m;
}
cv::Vec3b bgr(int r, int g, int b) { return {static_cast<uchar>(b), static_cast<uchar>(g), static_cast<uchar>(r)}; }

Masks segment(const cv::Mat& frame, json colors, const std::string& table = kTable) {
  NodeHarness h(builtin_registry(), "color.threshold", {{"colors", std::move(colors)}, {"table", table}});
  h.push("image", frame);
  EXPECT_TRUE(h.step()) << h.error();
  const Masks* m = h.out<Masks>("masks");
  return m ? *m : Masks{};
}

TEST(ColorThreshold, EachSwatchLandsInItsOwnMaskOnly) {
  std::vector<cv::Vec3b> px;
  for (const auto& s : kSwatches) px.push_back(bgr(s.r, s.g, s.b));
  const Masks masks = segment(row_of(px), json::array({"nocolor"}));
  ASSERT_EQ(masks.size(), std::size(kSwatches));
  for (size_t c = 0; c + 1 < masks.size(); ++c) EXPECT_LT(masks[c].name, masks[c + 1].name);  // name order
  for (const auto& m : masks) {
    ASSERT_EQ(m.mask.type(), CV_8UC1);
    for (size_t i = 0; i < px.size(); ++i)
      EXPECT_EQ(m.mask.at<uchar>(0, static_cast<int>(i)), m.name == kSwatches[i].color ? 255 : 0)
          << "mask " << m.name << ", swatch " << kSwatches[i].color;
  }
}

TEST(ColorThreshold, MasksFollowTheRequestedOrder) {
  const Masks masks = segment(row_of({bgr(35, 70, 200)}), json::array({"blue", "red"}));
  ASSERT_EQ(masks.size(), 2u);
  EXPECT_EQ(masks[0].name, "blue");
  EXPECT_EQ(masks[1].name, "red");
  EXPECT_EQ(masks[0].mask.at<uchar>(0, 0), 255);
  EXPECT_EQ(masks[1].mask.at<uchar>(0, 0), 0);
}

TEST(ColorThreshold, NccIgnoresIntensityRgbDoesNot) {
  ScratchDir dir;
  std::ofstream(dir / "t.json") << R"({"version": 1, "colors": {
      "red_ncc": {"ncc": {"r": [0.6, 1], "g": [0, 0.2]}, "intensity": [30, 765]},
      "red_rgb": {"rgb": {"r": [150, 255], "g": [0, 60], "b": [0, 60]}}}})";
  // Full, half and a quarter of the light on the same red surface, then too dark for the minimum.
  const Masks m = segment(row_of({bgr(210, 30, 30), bgr(105, 15, 15), bgr(52, 8, 8), bgr(20, 3, 3)}),
                          json::array({"red_ncc", "red_rgb"}), (dir / "t.json").string());
  ASSERT_EQ(m.size(), 2u);
  EXPECT_EQ(m[0].mask.at<uchar>(0, 0), 255);
  EXPECT_EQ(m[0].mask.at<uchar>(0, 1), 255);
  EXPECT_EQ(m[0].mask.at<uchar>(0, 2), 255);
  EXPECT_EQ(m[0].mask.at<uchar>(0, 3), 0);  // intensity 26 < 30
  EXPECT_EQ(m[1].mask.at<uchar>(0, 0), 255);
  EXPECT_EQ(m[1].mask.at<uchar>(0, 1), 0);
  EXPECT_EQ(m[1].mask.at<uchar>(0, 2), 0);
}

TEST(ColorThreshold, WhiteAndBlackByIntensity) {
  // white, mid grey, dark grey, R+G+B = 0, saturated white, saturated red
  const Masks m = segment(row_of({bgr(235, 235, 235), bgr(128, 128, 128), bgr(25, 25, 25), bgr(0, 0, 0),
                                  bgr(255, 255, 255), bgr(255, 0, 0)}),
                          json::array({"white", "black", "red"}));
  ASSERT_EQ(m.size(), 3u);
  const std::vector<int> white{255, 0, 0, 0, 255, 0}, black{0, 0, 255, 255, 0, 0}, red{0, 0, 0, 0, 0, 255};
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(m[0].mask.at<uchar>(0, i), white[static_cast<size_t>(i)]) << i;
    EXPECT_EQ(m[1].mask.at<uchar>(0, i), black[static_cast<size_t>(i)]) << i;
    EXPECT_EQ(m[2].mask.at<uchar>(0, i), red[static_cast<size_t>(i)]) << i;  // no chromaticity at 0
  }
}

TEST(ColorThreshold, RejectsNonBgrFrames) {
  NodeHarness h(builtin_registry(), "color.threshold", {{"table", kTable}});
  h.push("image", cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)));
  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find("BGR8"), std::string::npos);
}

// Random tests with bounds that hit the edge cases: absent, 0, 1, exact thirds, tight.
std::vector<ColorTest> random_tests(std::mt19937& rng) {
  std::vector<ColorTest> tests;
  ColorTable table;
  EXPECT_TRUE(load_color_table(kTable, table).empty());
  for (const auto& c : table.colors) tests.push_back(ops::compile_color(c));
  const uint32_t special[] = {0, 1, 21845, 21846, 32768, 65535, 65536};
  std::uniform_int_distribution<uint32_t> any(0, 65536), pick(0, 6);
  std::uniform_int_distribution<int> byte(0, 255), sum(0, 765);
  for (int i = 0; i < 24; ++i) {
    ColorTest t;
    t.ncc = i % 4 != 3;
    auto bound = [&] { return i % 2 ? special[pick(rng)] : any(rng); };
    t.r_lo = bound(), t.r_hi = bound(), t.g_lo = bound(), t.g_hi = bound();
    if (t.r_lo > t.r_hi) std::swap(t.r_lo, t.r_hi);
    if (t.g_lo > t.g_hi) std::swap(t.g_lo, t.g_hi);
    for (int k = 0; k < 3; ++k) {
      int a = byte(rng), b = byte(rng);
      t.lo[k] = static_cast<uint8_t>(std::min(a, b)), t.hi[k] = static_cast<uint8_t>(std::max(a, b));
    }
    int a = sum(rng), b = sum(rng);
    t.s_lo = static_cast<uint16_t>(i % 3 ? std::min(a, b) : 0),
    t.s_hi = static_cast<uint16_t>(i % 5 ? std::max(a, b) : 765);
    tests.push_back(t);
  }
  return tests;
}

cv::Mat random_frame(std::mt19937& rng, int w, int h) {
  cv::Mat f(h, w, CV_8UC3);
  cv::RNG cvrng(rng());
  cvrng.fill(f, cv::RNG::UNIFORM, 0, 256);
  // Edge pixels sprinkled in: black, saturated, grey, pure primaries.
  const cv::Vec3b edges[] = {{0, 0, 0},   {255, 255, 255}, {1, 1, 1},   {0, 0, 255},
                             {0, 255, 0}, {255, 0, 0},     {85, 85, 85}};
  std::uniform_int_distribution<int> xs(0, w - 1), ys(0, h - 1);
  for (int i = 0; i < w * h / 8; ++i) f.at<cv::Vec3b>(ys(rng), xs(rng)) = edges[i % 7];
  return f;
}

// Every vector path this processor runs (the baseline width, AVX2, AVX-512BW, AVX-512 with VBMI)
// against the scalar reference, and the default path too.
void expect_same(const cv::Mat& frame, const std::vector<ColorTest>& tests, const std::string& what) {
  std::vector<cv::Mat> vec, ref;
  ops::threshold_colors(frame, tests, ref, ops::ThresholdPath::scalar);
  auto paths = ops::threshold_paths();
  paths.push_back(ops::ThresholdPath::best);
  for (const auto path : paths) {
    ops::threshold_colors(frame, tests, vec, path);
    ASSERT_EQ(vec.size(), tests.size());
    for (size_t c = 0; c < tests.size(); ++c)
      ASSERT_EQ(cv::norm(vec[c], ref[c], cv::NORM_INF), 0)
          << what << ", path " << ops::path_name(path) << ", test " << c;
  }
}

TEST(ColorThreshold, ListsThePathsThisProcessorRuns) {
  const auto paths = ops::threshold_paths();
  ASSERT_FALSE(paths.empty());
  EXPECT_EQ(paths.front(), ops::ThresholdPath::scalar);
  for (const auto p : paths) std::cout << "[ info ] threshold path " << ops::path_name(p) << "\n";
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
  // The wider units are built on x86-64 (CMakeLists.txt): a processor with the instructions runs them.
  auto listed = [&](ops::ThresholdPath p) { return std::find(paths.begin(), paths.end(), p) != paths.end(); };
  EXPECT_TRUE(listed(ops::ThresholdPath::baseline));
  EXPECT_EQ(listed(ops::ThresholdPath::avx2), cv::checkHardwareSupport(CV_CPU_AVX2));
  EXPECT_EQ(listed(ops::ThresholdPath::avx512), cv::checkHardwareSupport(CV_CPU_AVX512_SKX));
  EXPECT_EQ(listed(ops::ThresholdPath::avx512_vbmi),
            cv::checkHardwareSupport(CV_CPU_AVX512_SKX) && cv::checkHardwareSupport(CV_CPU_AVX_512VBMI));
#endif
}

TEST(ColorThreshold, VectorPathEqualsScalarReference) {
  std::mt19937 rng(6);
  const auto tests = random_tests(rng);
  expect_same(random_frame(rng, 640, 480), tests, "640x480");
  for (int w = 1; w <= 40; ++w) expect_same(random_frame(rng, w, 3), tests, "width " + std::to_string(w));
  const cv::Mat big = random_frame(rng, 101, 37);
  expect_same(big(cv::Rect(3, 2, 67, 30)), tests, "ROI (rows not continuous)");
  // Every R+G+B from 0 to 765 against the shipped colours' bounds.
  std::vector<cv::Vec3b> all;
  for (int r = 0; r < 256; r += 5)
    for (int g = 0; g < 256; g += 5)
      for (int b = 0; b < 256; b += 15) all.push_back(bgr(r, g, b));
  all.push_back(bgr(255, 255, 255));
  expect_same(row_of(all), tests, "colour cube");
}

// Bounds placed on the pixels themselves: for each pixel an NCC test whose r and g bounds are
// ⌊65536·R/S⌋, ⌈65536·R/S⌉ and one step beyond, an intensity bound at S and S ± 1, and an RGB box
// at the channel values and one off, so every path meets ties (65536·R = k·S) and misses by one.
TEST(ColorThreshold, EveryPathAgreesAtTheBounds) {
  std::mt19937 rng(8);
  const cv::Mat frame = random_frame(rng, 331, 7);  // a width no vector divides
  std::uniform_int_distribution<int> xs(0, frame.cols - 1), ys(0, frame.rows - 1), pick(0, 3);
  std::vector<ColorTest> tests;
  for (int i = 0; i < 48; ++i) {
    const cv::Vec3b p = frame.at<cv::Vec3b>(ys(rng), xs(rng));
    const uint32_t R = p[2], G = p[1], B = p[0], S = R + G + B;
    auto near = [&](uint32_t c) -> uint32_t {
      if (S == 0) return 0;
      const uint32_t fl = 65536 * c / S, ce = (65536 * c + S - 1) / S;
      const uint32_t options[] = {fl, ce, fl > 0 ? fl - 1 : 0, std::min<uint32_t>(ce + 1, 65536)};
      return options[pick(rng)];
    };
    ColorTest t;
    t.ncc = i % 3 != 2;
    if (i % 2) {
      t.r_lo = near(R), t.g_hi = near(G);
    } else {
      t.r_hi = near(R), t.g_lo = near(G);
    }
    const int ds[] = {-1, 0, 1, 0};
    const auto at = [&](int v, int lo, int hi) { return static_cast<uint16_t>(std::clamp(v + ds[pick(rng)], lo, hi)); };
    if (i % 4 == 0) t.s_lo = at(static_cast<int>(S), 0, 765);
    if (i % 4 == 1) t.s_hi = at(static_cast<int>(S), 0, 765);
    for (int k = 0; k < 3; ++k) {
      t.lo[k] = static_cast<uint8_t>(at(p[2 - k], 0, 255) - (i % 5 == 0 ? 0 : std::min<int>(p[2 - k], 3)));
      t.hi[k] = static_cast<uint8_t>(std::max<int>(t.lo[k], at(p[2 - k], 0, 255)));
    }
    tests.push_back(t);
  }
  expect_same(frame, tests, "bounds at the pixels");
  // The reference on r = 1/3 against the bound 21846/65536 (just above a third):
  // 65536·R ≥ 21846·S fails (65536 < 65538), r ≤ 21846/65536 passes.
  ColorTest lo, hi;
  lo.r_lo = 21846, hi.r_hi = 21846;
  std::vector<cv::Mat> m;
  ops::threshold_colors(row_of({bgr(1, 1, 1), bgr(85, 85, 85)}), {lo, hi}, m, ops::ThresholdPath::scalar);
  EXPECT_EQ(m[0].at<uchar>(0, 0), 0);
  EXPECT_EQ(m[1].at<uchar>(0, 0), 255);
  EXPECT_EQ(m[0].at<uchar>(0, 1), 0);
  EXPECT_EQ(m[1].at<uchar>(0, 1), 255);
}

TEST(ColorThreshold, IntegerTestMeansTheFractions) {
  // The scalar reference against r = R/S, g = G/S in floating point, away from the 1/65536 grid.
  ColorTable table;
  ASSERT_TRUE(load_color_table(kTable, table).empty());
  std::mt19937 rng(7);
  const cv::Mat frame = random_frame(rng, 200, 100);
  for (const auto& rule : table.colors) {
    if (rule.space != ColorRule::Space::ncc) continue;
    std::vector<cv::Mat> masks;
    ops::threshold_colors(frame, {ops::compile_color(rule)}, masks, ops::ThresholdPath::scalar);
    for (int y = 0; y < frame.rows; ++y)
      for (int x = 0; x < frame.cols; ++x) {
        const cv::Vec3b p = frame.at<cv::Vec3b>(y, x);
        const int S = p[0] + p[1] + p[2];
        bool in = S >= rule.intensity[0] && S <= rule.intensity[1];
        if (S > 0) {
          const double r = double(p[2]) / S, g = double(p[1]) / S;
          bool on_grid = false;
          for (double d : {r - rule.r[0], r - rule.r[1], g - rule.g[0], g - rule.g[1]}) on_grid |= std::abs(d) < 1e-4;
          if (on_grid) continue;  // a bound within rounding of the pixel: either answer is right
          in = in && r >= rule.r[0] && r <= rule.r[1] && g >= rule.g[0] && g <= rule.g[1];
        }
        ASSERT_EQ(masks[0].at<uchar>(y, x) != 0, in) << rule.name << " at " << x << "," << y;
      }
  }
}

}  // namespace
}  // namespace fovea::testing
