// io.image_writer: file names from the seq pattern, folders made, files read back equal, errors.

#include <opencv2/imgcodecs.hpp>

#include "operator_test_support.hpp"
#include "operators/io/image_writer.hpp"

namespace fovea::testing {
namespace {

using ops::ImageWriter;

cv::Mat frame(uchar level) {
  cv::Mat m(12, 16, CV_8UC3, cv::Scalar(level, 255 - level, 7));
  m.at<cv::Vec3b>(3, 5) = cv::Vec3b(1, 2, 3);
  return m;
}

NodeHarness writer(const std::string& path) {
  return NodeHarness(builtin_registry(), "io.image_writer", {{"path", path}});
}

int64_t written(NodeHarness& h) { return dynamic_cast<ImageWriter&>(h.node()).written(); }

TEST(ImageWriter, ExpandsPrintfStyleSeqDirectives) {
  EXPECT_EQ(ImageWriter::expand("out/frame_%04d.png", 7), "out/frame_0007.png");
  EXPECT_EQ(ImageWriter::expand("f%d.png", 123), "f123.png");
  EXPECT_EQ(ImageWriter::expand("f%5d.png", 12), "f   12.png");
  EXPECT_EQ(ImageWriter::expand("f%02d.png", 12345), "f12345.png");
  EXPECT_EQ(ImageWriter::expand("100%%_%d/x.png", 3), "100%_3/x.png");
  EXPECT_EQ(ImageWriter::expand("still.png", 3), "still.png");
  EXPECT_THROW(ImageWriter::expand("f%s.png", 1), std::invalid_argument);
  EXPECT_THROW(ImageWriter::expand("f%", 1), std::invalid_argument);
  EXPECT_THROW(ImageWriter::expand("f%04x.png", 1), std::invalid_argument);
}

TEST(ImageWriter, WritesOneFilePerWaveIntoNewFolders) {
  ScratchDir dir;
  NodeHarness h = writer((dir / "a/b/frame_%04d.png").string());
  EXPECT_FALSE(std::filesystem::exists(dir / "a"));
  for (uchar i = 0; i < 3; ++i) {
    h.push("image", frame(static_cast<uchar>(40 * i)));
    ASSERT_TRUE(h.step()) << h.error();
  }
  EXPECT_EQ(written(h), 3);
  for (uchar i = 0; i < 3; ++i) {
    const auto file = dir / "a/b" / ("frame_000" + std::to_string(i) + ".png");
    ASSERT_TRUE(std::filesystem::exists(file)) << file;
    cv::Mat back = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    EXPECT_EQ(cv::norm(back, frame(static_cast<uchar>(40 * i)), cv::NORM_INF), 0) << file;
  }
}

TEST(ImageWriter, KeepsMono8AndSkipsEmptyWaves) {
  ScratchDir dir;
  NodeHarness h = writer((dir / "m%d.png").string());
  ASSERT_TRUE(h.step());  // nothing pushed: the port is empty this wave
  EXPECT_EQ(written(h), 0);
  cv::Mat gray(5, 6, CV_8UC1, cv::Scalar(99));
  h.push("image", gray);
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_FALSE(std::filesystem::exists(dir / "m0.png"));
  cv::Mat back = cv::imread((dir / "m1.png").string(), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_8UC1);
  EXPECT_EQ(cv::norm(back, gray, cv::NORM_INF), 0);
}

TEST(ImageWriter, RelativePatternResolvesAgainstTheGraphFolder) {
  ScratchDir dir;
  NodeHarness h(builtin_registry(), "io.image_writer", {{"path", "out/%d.bmp"}}, dir.path());
  h.push("image", frame(1));
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_TRUE(std::filesystem::exists(dir / "out/0.bmp"));
}

TEST(ImageWriter, BadPatternOrFormatIsAConfigError) {
  EXPECT_THROW(writer("/tmp/f%s.png"), ConfigError);
  EXPECT_THROW(writer("/tmp/f%d.nosuchformat"), ConfigError);
  EXPECT_THROW(NodeHarness(builtin_registry(), "io.image_writer"), std::invalid_argument);
}

TEST(ImageWriter, FailedWriteNamesTheFileAndTheNextWaveWrites) {
  ScratchDir dir;
  std::filesystem::create_directories(dir / "f0.png");  // a folder where the first file should go
  NodeHarness h = writer((dir / "f%d.png").string());
  h.push("image", frame(1));
  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find((dir / "f0.png").string()), std::string::npos) << h.error();
  h.push("image", frame(2));
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_TRUE(std::filesystem::is_regular_file(dir / "f1.png"));
  EXPECT_EQ(written(h), 1);
}

}  // namespace
}  // namespace fovea::testing
