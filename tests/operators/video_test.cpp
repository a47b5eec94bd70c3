// io.video: reads tests/data/video/clip.avi (see its README), an image sequence and a GStreamer
// test pipeline; end of stream, loop, relative paths, bad files.

#include <fstream>

#include <opencv2/imgcodecs.hpp>

#include "operator_test_support.hpp"

namespace fovea::testing {
namespace {

constexpr int kFrames = 8;
const cv::Size kSize(64, 48);

// Frame i of clip.avi is a flat gray of level 20 + 25 i: after JPEG still told apart by its mean.
double level(int i) { return 20.0 + 25.0 * i; }
double mean_level(const cv::Mat& frame) { return cv::mean(frame)[0]; }
std::string clip() { return test_data("video/clip.avi").string(); }

NodeHarness video(json params, const std::filesystem::path& graph_dir = std::filesystem::current_path()) {
  return NodeHarness(builtin_registry(), "io.video", std::move(params), graph_dir);
}

TEST(Video, DeclaresALiveSource) {
  const NodeSpec* spec = builtin_registry().find("io.video");
  ASSERT_NE(spec, nullptr);
  EXPECT_EQ(spec->source, SourceKind::live);
  EXPECT_EQ(spec->output("image")->type, "image");
  EXPECT_TRUE(spec->param("uri")->required());
}

TEST(Video, ReadsEveryFrameInOrderThenEnds) {
  NodeHarness h = video({{"uri", clip()}});
  for (int i = 0; i < kFrames; ++i) {
    ASSERT_TRUE(h.step()) << h.error();
    const cv::Mat* frame = h.out<cv::Mat>("image");
    ASSERT_NE(frame, nullptr) << "frame " << i;
    EXPECT_EQ(frame->type(), CV_8UC3);
    EXPECT_EQ(frame->size(), kSize);
    EXPECT_NEAR(mean_level(*frame), level(i), 4.0) << "frame " << i;
  }
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.eos());
  EXPECT_FALSE(h.output("image"));
}

TEST(Video, LoopRewindsToTheFirstFrame) {
  NodeHarness h = video({{"uri", clip()}, {"loop", true}});
  for (int i = 0; i < 2 * kFrames + 1; ++i) {
    ASSERT_TRUE(h.step()) << h.error();
    ASSERT_FALSE(h.eos());
    EXPECT_NEAR(mean_level(*h.out<cv::Mat>("image")), level(i % kFrames), 4.0) << "wave " << i;
  }
}

TEST(Video, RelativeFileResolvesAgainstTheGraphFolder) {
  NodeHarness h = video({{"uri", "video/clip.avi"}}, test_data(""));
  EXPECT_EQ(h.run_source(100), kFrames);
}

TEST(Video, EachBackEndReadsTheClipAtTheGivenRate) {
  for (const char* api : {"auto", "ffmpeg"}) {
    NodeHarness h = video({{"uri", clip()}, {"api", api}, {"rate", 25}});
    EXPECT_DOUBLE_EQ(h.node().period(), 0.04);
    EXPECT_EQ(h.run_source(100), kFrames) << api;
  }
  EXPECT_EQ(video({{"uri", clip()}}).node().period(), 0.0);
  EXPECT_THROW(video({{"uri", clip()}, {"api", "dshow"}}), std::invalid_argument);
}

TEST(Video, ReadsAnImageSequencePattern) {
  ScratchDir dir;
  for (int i = 0; i < 3; ++i) {
    cv::Mat frame(kSize, CV_8UC3, cv::Scalar::all(level(i)));
    ASSERT_TRUE(cv::imwrite((dir / ("f_" + std::to_string(i) + ".png")).string(), frame));
  }
  NodeHarness h = video({{"uri", "f_%d.png"}}, dir.path());
  for (int i = 0; i < 3; ++i) {
    ASSERT_TRUE(h.step()) << h.error();
    ASSERT_NE(h.out<cv::Mat>("image"), nullptr);
    EXPECT_EQ(mean_level(*h.out<cv::Mat>("image")), level(i));
  }
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.eos());
}

TEST(Video, GStreamerPipelineEndsWithItsStream) {
  const std::string pipeline = "videotestsrc num-buffers=3 ! video/x-raw,width=64,height=48 ! videoconvert ! appsink";
  std::unique_ptr<NodeHarness> h;
  try {
    h = std::make_unique<NodeHarness>(builtin_registry(), "io.video", json{{"uri", pipeline}});
  } catch (const ConfigError& e) {
    GTEST_SKIP() << "GStreamer cannot run the test pipeline here: " << e.what();
  }
  EXPECT_EQ(h->run_source(100), 3);
  EXPECT_TRUE(h->eos());
}

TEST(Video, MissingOrBrokenFileIsAConfigError) {
  ScratchDir dir;
  try {
    video({{"uri", "none.avi"}}, dir.path());
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "io.video: no such video file " + (dir / "none.avi").string());
  }
  std::ofstream(dir / "broken.avi") << "not a video";
  EXPECT_THROW(video({{"uri", "broken.avi"}}, dir.path()), ConfigError);
}

}  // namespace
}  // namespace fovea::testing
