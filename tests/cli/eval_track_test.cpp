// `fovea eval-track` on a tiny generated sequence: the output format of DESIGN §13, the order of
// the trackers, the protocol's track selection, and sane numbers (a static scene is tracked
// perfectly by the contour graph). No timing assertions.

#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/cli/run_process.hpp"
#include "tests/cli/temp_dir.hpp"

namespace fovea::test {
namespace {

constexpr int kFrames = 12;

// A static scene: a grey background textured at the sides and a "person" (a bright box with a darker stripe
// and a head circle) at (60, 30, 40, 70); its id 1 has a box in every frame, id 2 in three only.
void write_sequence(const std::filesystem::path& dir) {
  cv::Mat frame(120, 160, CV_8UC3, cv::Scalar(60, 70, 80));
  // Texture away from the person: edges next to the model would join it (eq. 3 without a mask).
  for (int x = 0; x < 160; x += 10)
    if (x < 45 || x > 115) cv::line(frame, {x, 0}, {x + 5, 119}, cv::Scalar(90, 90, 90), 1);
  cv::rectangle(frame, cv::Rect(60, 45, 40, 55), cv::Scalar(30, 30, 200), cv::FILLED);
  cv::rectangle(frame, cv::Rect(60, 65, 40, 8), cv::Scalar(200, 200, 200), cv::FILLED);
  cv::circle(frame, {80, 37}, 8, cv::Scalar(150, 180, 220), cv::FILLED);
  std::ofstream gt(dir / "gt.txt");
  for (int i = 0; i < kFrames; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "f_%03d.png", i);
    cv::imwrite((dir / name).string(), frame);
    gt << i + 1 << ",1,60,29,40,71,1,-1,-1,-1\n";
    if (i < 3) gt << i + 1 << ",2,5,5,20,20,1,-1,-1,-1\n";
  }
}

TEST(EvalTrack, PrintsOneLinePerTrackerBaselinesFirstAndTracksAStaticScene) {
  TempDir dir("fovea-eval-track");
  write_sequence(dir.path());
  const auto r = run_fovea({"eval-track", (dir.path() / "f_%03d.png").string(), (dir.path() / "gt.txt").string(),
                            "--min-boxes", "5", "--graph", FOVEA_SOURCE_DIR "/graphs/behaviours/track_person.json"},
                           Streams::separate);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_NE(r.err.find("track 1"), std::string::npos) << r.err;  // progress goes to stderr
  const std::regex line(
      R"((\w+): tracks=(\d+) frames=(\d+) success=(\d\.\d{3}) centre=(\d\.\d{3}) ms_per_frame=(\d+\.\d{2}))");
  std::istringstream out(r.out);
  std::vector<std::string> names;
  std::string l;
  while (std::getline(out, l)) {
    std::smatch m;
    ASSERT_TRUE(std::regex_match(l, m, line)) << l;
    names.push_back(m[1]);
    EXPECT_EQ(m[2], "1") << l;                          // id 2 has too few boxes
    EXPECT_EQ(m[3], std::to_string(kFrames - 1)) << l;  // every frame after the startup one
    const double success = std::stod(m[4]), centre = std::stod(m[5]);
    EXPECT_LE(success, 1.0);
    EXPECT_LE(centre, 1.0);
    if (m[1] == "own") {
      EXPECT_EQ(m[4], "1.000") << l;
      EXPECT_EQ(m[5], "1.000") << l;
    }
    if (m[1] == "csrt") {
      EXPECT_EQ(m[5], "1.000") << l;  // a static scene is easy for every tracker
    }
  }
  EXPECT_EQ(names, (std::vector<std::string>{"camshift", "kcf", "csrt", "own"}));
}

TEST(EvalTrack, TrackerSubsetAndBadGroundTruth) {
  TempDir dir("fovea-eval-track");
  write_sequence(dir.path());
  const std::string video = (dir.path() / "f_%03d.png").string();
  auto r = run_fovea({"eval-track", video, (dir.path() / "gt.txt").string(), "--min-boxes", "5", "--trackers", "own",
                      "-q", "--graph", FOVEA_SOURCE_DIR "/graphs/behaviours/track_person.json"},
                     Streams::separate);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("own: tracks=1 frames=11 success=1.000 centre=1.000 ms_per_frame=", 0), 0U) << r.out;
  EXPECT_EQ(r.err, "");
  // --trace: a header, then one line per scored frame.
  const auto trace = dir.path() / "trace.csv";
  r = run_fovea({"eval-track", video, (dir.path() / "gt.txt").string(), "--min-boxes", "5", "--trackers", "own", "-q",
                 "--trace", trace.string(), "--graph", FOVEA_SOURCE_DIR "/graphs/behaviours/track_person.json"},
                Streams::separate);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  {
    std::ifstream in(trace);
    std::string header, row;
    std::getline(in, header);
    EXPECT_EQ(header, "tracker,track,frame,x,y,w,h,gt_x,gt_y,gt_w,gt_h");
    int rows = 0;
    while (std::getline(in, row)) ++rows;
    EXPECT_EQ(rows, kFrames - 1);
  }
  // The combined graph loads and runs under the same protocol (its figures: docs/person-following-eval.md).
  r = run_fovea({"eval-track", video, (dir.path() / "gt.txt").string(), "--min-boxes", "5", "--trackers", "own", "-q",
                 "--graph", FOVEA_SOURCE_DIR "/graphs/behaviours/track_person_combined.json"},
                Streams::separate);
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_EQ(r.out.rfind("own: tracks=1 frames=11 ", 0), 0U) << r.out;
  {
    std::ofstream bad(dir.path() / "bad.txt");
    bad << "1,1,60,29,40,71,1\n2,1,oops\n";
  }
  r = run_fovea({"eval-track", video, (dir.path() / "bad.txt").string()}, Streams::separate);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("bad.txt:2:"), std::string::npos) << r.err;
  r = run_fovea({"eval-track", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("ms_per_frame"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace fovea::test
