// io.image_folder: file-name order, end of stream, loop, decoding modes, bad files and folders.

#include <fstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "operator_test_support.hpp"

namespace fovea::testing {
namespace {

const std::vector<std::string> kTestImages{"apple.png", "blobs.png", "fruits.png", "orange.png", "smarties.png"};

NodeHarness folder(const std::filesystem::path& dir, json more = json::object()) {
  more["path"] = dir.string();
  return NodeHarness(builtin_registry(), "io.image_folder", more);
}

std::vector<std::string> play(NodeHarness& h, int waves) {
  std::vector<std::string> names;
  for (int i = 0; i < waves && !h.eos(); ++i) {
    EXPECT_TRUE(h.step()) << h.error();
    if (const Text* file = h.out<Text>("file")) names.push_back(file->text);
  }
  return names;
}

void write_image(const std::filesystem::path& file, uchar level) {
  ASSERT_TRUE(cv::imwrite(file.string(), cv::Mat(8, 12, CV_8UC3, cv::Scalar::all(level))));
}

TEST(ImageFolder, DeclaresAFileSource) {
  const NodeSpec* spec = builtin_registry().find("io.image_folder");
  ASSERT_NE(spec, nullptr);
  EXPECT_EQ(spec->source, SourceKind::file);
  EXPECT_EQ(spec->output("image")->type, "image");
  EXPECT_EQ(spec->output("file")->type, "text");
  EXPECT_TRUE(spec->param("path")->required());
}

TEST(ImageFolder, PlaysImagesInFileNameOrderThenEnds) {
  NodeHarness h = folder(test_data("images"));
  std::vector<std::string> names;
  for (size_t i = 0; i < kTestImages.size(); ++i) {
    ASSERT_TRUE(h.step()) << h.error();
    const cv::Mat* image = h.out<cv::Mat>("image");
    ASSERT_NE(image, nullptr);
    EXPECT_EQ(image->type(), CV_8UC3);
    EXPECT_EQ(image->size(), cv::Size(160, 120));
    names.push_back(h.out<Text>("file")->text);
    EXPECT_FALSE(h.eos());
  }
  EXPECT_EQ(names, kTestImages);
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.eos());
  EXPECT_FALSE(h.output("image"));
  EXPECT_FALSE(h.output("file"));
}

TEST(ImageFolder, RunSourceCountsEveryImage) {
  NodeHarness h = folder(test_data("images"));
  EXPECT_EQ(h.run_source(100), static_cast<int>(kTestImages.size()));
  EXPECT_TRUE(h.eos());
}

TEST(ImageFolder, FramesEqualTheFilesOnDisk) {
  NodeHarness h = folder(test_data("images"));
  for (const auto& name : kTestImages) {
    ASSERT_TRUE(h.step()) << h.error();
    cv::Mat expected = cv::imread((test_data("images") / name).string(), cv::IMREAD_COLOR);
    EXPECT_EQ(cv::norm(*h.out<cv::Mat>("image"), expected, cv::NORM_INF), 0) << name;
  }
}

TEST(ImageFolder, LoopStartsAgainAndNeverEnds) {
  NodeHarness h = folder(test_data("images"), {{"loop", true}});
  std::vector<std::string> names = play(h, 12);
  ASSERT_EQ(names.size(), 12u);
  EXPECT_FALSE(h.eos());
  for (size_t i = 0; i < names.size(); ++i) EXPECT_EQ(names[i], kTestImages[i % kTestImages.size()]);
}

TEST(ImageFolder, ColorModes) {
  NodeHarness gray = folder(test_data("images"), {{"color", "gray"}});
  ASSERT_TRUE(gray.step());
  EXPECT_EQ(gray.out<cv::Mat>("image")->type(), CV_8UC1);

  ScratchDir dir;
  cv::Mat bgra(4, 4, CV_8UC4, cv::Scalar(1, 2, 3, 4));
  ASSERT_TRUE(cv::imwrite((dir / "a.png").string(), bgra));
  NodeHarness unchanged = folder(dir.path(), {{"color", "unchanged"}});
  ASSERT_TRUE(unchanged.step());
  EXPECT_EQ(unchanged.out<cv::Mat>("image")->type(), CV_8UC4);
}

TEST(ImageFolder, MatchesExtensionsInAnyCaseAndSkipsOtherFiles) {
  ScratchDir dir;
  write_image(dir / "e.jpeg", 10);
  write_image(dir / "b.JPG", 20);
  write_image(dir / "a.Png", 30);
  write_image(dir / "d.ppm", 40);
  write_image(dir / "c.bmp", 50);
  write_image(dir / "f.tiff", 60);
  std::ofstream(dir / "notes.txt") << "not an image\n";
  std::filesystem::create_directory(dir / "g.png");  // a folder, whatever its name
  NodeHarness h = folder(dir.path());
  EXPECT_EQ(play(h, 10), (std::vector<std::string>{"a.Png", "b.JPG", "c.bmp", "d.ppm", "e.jpeg"}));
  EXPECT_TRUE(h.eos());
}

TEST(ImageFolder, UnreadableFileFailsOneWaveThenTheNextIsRead) {
  ScratchDir dir;
  write_image(dir / "a.png", 10);
  std::ofstream(dir / "b.png") << "this is not a PNG";
  write_image(dir / "c.png", 30);
  NodeHarness h = folder(dir.path());
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(h.out<Text>("file")->text, "a.png");

  EXPECT_FALSE(h.step());
  EXPECT_NE(h.error().find((dir / "b.png").string()), std::string::npos) << h.error();
  EXPECT_FALSE(h.output("image"));
  EXPECT_FALSE(h.eos());

  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_EQ(h.out<Text>("file")->text, "c.png");
  EXPECT_EQ(h.out<cv::Mat>("image")->at<cv::Vec3b>(0, 0), cv::Vec3b(30, 30, 30));
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.eos());
}

TEST(ImageFolder, MissingOrEmptyFolderIsAConfigError) {
  ScratchDir dir;
  try {
    folder(dir / "nowhere");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "io.image_folder: no such folder " + (dir / "nowhere").string());
  }
  std::ofstream(dir / "readme.txt") << "no images here\n";
  try {
    folder(dir.path());
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), "io.image_folder: no png/jpg/bmp/ppm images in " + dir.path().string());
  }
}

TEST(ImageFolder, PathIsRequiredAndResolvesAgainstTheGraphFolder) {
  EXPECT_THROW(NodeHarness(builtin_registry(), "io.image_folder"), std::invalid_argument);
  NodeHarness h(builtin_registry(), "io.image_folder", {{"path", "images"}}, test_data(""));
  EXPECT_EQ(h.run_source(100), static_cast<int>(kTestImages.size()));
}

TEST(ImageFolder, RateSetsThePeriod) {
  EXPECT_EQ(folder(test_data("images")).node().period(), 0.0);
  EXPECT_DOUBLE_EQ(folder(test_data("images"), {{"rate", 20}}).node().period(), 0.05);
}

}  // namespace
}  // namespace fovea::testing
