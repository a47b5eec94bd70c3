#pragma once
// color.threshold — colour segmentation with the colour table (paper §3.1): one 0/255 mask per
// requested colour.
//
// Inputs:   image (image, trigger)  BGR8 frame
// Outputs:  masks (mask)            one mono8 mask (255 = the pixel has the colour) per colour,
//                                   named after it, in the order of `colors`
// Params:   colors (string list, default ["nocolor"])  colour names of the table; "nocolor" =
//                                   every colour of the table, in name order
//           table  (path, default graphs/models/colors.json)  the colour table
//                                   (operators/color/color_table.hpp). Relative paths given in a
//                                   graph resolve against the graph's folder; the default, left
//                                   relative, is looked up in the graph's folder and each parent,
//                                   then in the current directory, so a graph anywhere in the
//                                   repository finds the repository's table.
// Events:   none
//
// The per-pixel test has no division: r = R/S ≥ lo (S = R+G+B) is 65536·R ≥ k·S with
// k = round(65536·lo), evaluated as S − R ≤ ⌊(65536 − k)·S / 65536⌋ (a 16-bit high multiply), and
// r ≤ hi as R ≤ ⌊k·S / 65536⌋ (a 16-bit high multiply). Bounds therefore act as multiples of
// 1/65536. The vector paths (threshold_kernel.hpp) use OpenCV's universal intrinsics at three
// widths: the baseline (16 pixels a step on SSE2), AVX2 (32) and AVX-512BW (64, loading with
// VBMI's byte permutes where the processor has them), the wider ones built in their own units and
// chosen at run time by cv::checkHardwareSupport, so one binary runs on robots without them. The scalar reference
// evaluates the same inequalities in 64-bit integers; the tests hold every path to its bytes. A malformed table or an
// unknown colour name is a configuration error at load time.

#include <cstdint>
#include <vector>

#include "engine/node.hpp"
#include "operators/color/color_table.hpp"

namespace fovea::ops {

// A colour rule in the integer form the per-pixel test uses.
struct ColorTest {
  bool ncc = true;
  // ncc: 65536-scaled bounds of r and g; a lower bound of 0 or an upper bound of 65536 is absent.
  uint32_t r_lo = 0, r_hi = 65536, g_lo = 0, g_hi = 65536;
  // rgb: channel bounds
  uint8_t lo[3] = {0, 0, 0}, hi[3] = {255, 255, 255};  // R, G, B
  uint16_t s_lo = 0, s_hi = 765;                       // intensity R+G+B
};
ColorTest compile_color(const ColorRule& rule);

// How threshold_colors tests pixels: the scalar reference on every pixel, or a vector width (the
// tail of a row that no whole vector covers falls to the narrower paths). `best` = the widest the
// processor supports.
enum class ThresholdPath { scalar, baseline, avx2, avx512, avx512_vbmi, best };
// The paths this build can run on this processor, scalar first, the widest last.
std::vector<ThresholdPath> threshold_paths();
const char* path_name(ThresholdPath path);

// One mask per test, allocated here (CV_8UC1, the frame's size). A path the processor lacks is an
// std::invalid_argument.
void threshold_colors(const cv::Mat& bgr, const std::vector<ColorTest>& tests, std::vector<cv::Mat>& masks,
                      ThresholdPath path = ThresholdPath::best);

class ColorThreshold final : public Node {
 public:
  static constexpr In<cv::Mat> kImage{0};
  static constexpr Out<Masks> kMasks{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;

 private:
  std::vector<std::string> names_;
  std::vector<ColorTest> tests_;
};

}  // namespace fovea::ops
