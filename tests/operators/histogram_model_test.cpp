// color.histogram_model: the two peaks of a two-coloured shirt, normalisation, pure colours at
// r = 1 and g = 1 kept in the last bins (calcHist's exclusive upper bound), bins, the model on
// every frame, rebuilding.

#include "operators/color/histogram_model.hpp"
#include "person_test_support.hpp"

namespace fovea::testing {
namespace {

NodeHarness histogram(json params) {
  return NodeHarness(builtin_registry(), "color.histogram_model", std::move(params));
}

cv::Mat model_of(NodeHarness& h, const cv::Mat& frame) {
  h.push("image", frame);
  EXPECT_TRUE(h.step()) << h.error();
  const cv::Mat* m = h.out<cv::Mat>("model");
  return m ? *m : cv::Mat();
}

// The bin of a BGR colour, as the model bins it.
cv::Point bin_of(const cv::Scalar& bgr, int bins = 32) {
  const double s = bgr[0] + bgr[1] + bgr[2];
  return {static_cast<int>(bgr[1] / s * bins), static_cast<int>(bgr[2] / s * bins)};  // (g col, r row)
}

TEST(HistogramModel, TwoColouredShirtHasTwoPeaks) {
  cv::Mat f = background();
  const cv::Scalar red(40, 50, 190), blue(180, 70, 40);
  const cv::Rect shirt(50, 20, 40, 60);
  paint_shirt(f, shirt, red, blue);
  NodeHarness h = histogram({{"region", rect_json(shirt)}});
  const cv::Mat m = model_of(h, f);
  ASSERT_EQ(m.size(), cv::Size(32, 32));
  ASSERT_EQ(m.type(), CV_32FC1);
  double peak = 0;
  cv::minMaxLoc(m, nullptr, &peak);
  EXPECT_FLOAT_EQ(static_cast<float>(peak), 1.0f);
  // Each colour's 3x3 neighbourhood of bins holds about half of the mass.
  const double total = cv::sum(m)[0];
  for (const auto& c : {red, blue}) {
    const cv::Point b = bin_of(c);
    const double near = cv::sum(m(cv::Rect(b.x - 1, b.y - 1, 3, 3)))[0];
    EXPECT_GT(near / total, 0.4) << "colour " << c;
  }
  ASSERT_EQ(h.events().size(), 1u);
  const json& e = h.events()[0].payload;
  EXPECT_EQ(e["kind"], "rg_histogram");
  EXPECT_EQ(e["pixels"], 2400);
  EXPECT_EQ(e["bins"], 32);
}

TEST(HistogramModel, PureColoursStayInTheLastBins) {
  cv::Mat f(10, 20, CV_8UC3, cv::Scalar(0, 0, 255));   // pure red: r = 1
  f(cv::Rect(10, 0, 10, 10)) = cv::Scalar(0, 255, 0);  // pure green: g = 1
  NodeHarness h = histogram({{"region", rect_json({0, 0, 20, 10})}});
  const cv::Mat m = model_of(h, f);
  EXPECT_FLOAT_EQ(m.at<float>(31, 0), 1.0f);
  EXPECT_FLOAT_EQ(m.at<float>(0, 31), 1.0f);
  EXPECT_FLOAT_EQ(static_cast<float>(cv::sum(m)[0]), 2.0f);  // nothing lost
}

TEST(HistogramModel, BinsDarkPixelsAndEveryFrame) {
  cv::Mat f(10, 10, CV_8UC3, cv::Scalar(0, 0, 0));
  f(cv::Rect(0, 0, 5, 10)) = cv::Scalar(50, 60, 70);
  NodeHarness h = histogram({{"region", rect_json({0, 0, 10, 10})}, {"bins", 8}});
  const cv::Mat m = model_of(h, f);
  ASSERT_EQ(m.size(), cv::Size(8, 8));
  EXPECT_EQ(h.events()[0].payload["pixels"], 50);  // the black half is not counted
  const cv::Mat again = model_of(h, background());
  EXPECT_EQ(again.data, m.data);  // the same model on every frame, not rebuilt
  EXPECT_TRUE(h.events().empty());
  h.set_param("rebuild", true);
  const cv::Mat rebuilt = model_of(h, background());
  EXPECT_NE(rebuilt.data, m.data);
  EXPECT_FLOAT_EQ(m.at<float>(bin_of({50, 60, 70}, 8).y, bin_of({50, 60, 70}, 8).x), 1.0f);  // unchanged
}


TEST(HistogramModel, SurroundDiscountsColoursAroundTheRegion) {
  // Shirt red over grey; the background around it is the same grey: with surround the grey's
  // bin drops near 0 (common around), the red stays at 1 (only in the region).
  cv::Mat f(120, 160, CV_8UC3, cv::Scalar(120, 120, 120));
  const cv::Rect shirt(60, 40, 40, 40);
  f(cv::Rect(60, 40, 40, 20)) = cv::Scalar(40, 50, 190);
  NodeHarness plain = histogram({{"region", rect_json(shirt)}});
  NodeHarness disc = histogram({{"region", rect_json(shirt)}, {"surround", 0.5}});
  const cv::Mat m0 = model_of(plain, f), m1 = model_of(disc, f);
  const cv::Point red = bin_of(cv::Scalar(40, 50, 190)), grey = bin_of(cv::Scalar(120, 120, 120));
  EXPECT_FLOAT_EQ(m0.at<float>(grey), 1.0f);  // half the region each: both peaks at 1
  EXPECT_FLOAT_EQ(m1.at<float>(red), 1.0f);
  // Grey: 800 of the region's 1600 pixels, every one of the ring's 80 × 80 - 1600 = 4800.
  EXPECT_NEAR(m1.at<float>(grey), 0.5 / (0.5 + 1.0), 1e-6);
  EXPECT_FLOAT_EQ(m1.at<float>(0, 0), 0.0f);
}


TEST(HistogramModel, IntensityBinsTellBlackFromGrey) {
  // A black coat (30, 30, 30) over grey trousers (120): the same r–g chromaticity, so r–g gives
  // the grey street full probability; with 4 intensity bins only the coat's bin is 1.
  cv::Mat f(120, 160, CV_8UC3, cv::Scalar(120, 120, 120));
  const cv::Rect coat(60, 40, 40, 40);
  f(coat) = cv::Scalar(30, 30, 30);
  NodeHarness h = histogram({{"region", rect_json(coat)}, {"bins", 16}, {"intensity_bins", 4}});
  const cv::Mat m = model_of(h, f);
  ASSERT_EQ(m.size(), cv::Size(16, 64));
  EXPECT_EQ(h.events().at(0).payload["kind"], "rgi_histogram");
  const cv::Mat index = ops::rgi_bin_index(f, 16, 4, 10);
  EXPECT_FLOAT_EQ(m.ptr<float>()[index.at<int>(50, 70)], 1.0f);  // the coat's bin
  EXPECT_FLOAT_EQ(m.ptr<float>()[index.at<int>(10, 10)], 0.0f);  // the street's
  EXPECT_EQ(index.at<int>(50, 70), (0 * 16 + 5) * 16 + 5);       // 30·16/90 = 5, i = 90·4/768 = 0

  NodeHarness bp(builtin_registry(), "color.backproject", {{"threshold", 0}});
  bp.push("image", f);
  bp.push("model", m);
  ASSERT_TRUE(bp.step()) << bp.error();
  const cv::Mat p = *bp.out<cv::Mat>("image");
  EXPECT_EQ(cv::countNonZero(p), coat.area());
  EXPECT_EQ(p.at<uchar>(50, 70), 255);
}

}  // namespace
}  // namespace fovea::testing
