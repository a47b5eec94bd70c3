// ctest `golden.detects_change`: `fovea test` fails with a readable diff when an expected file of
// a golden case is altered — one JSON-lines value and one image pixel — names the file, the line,
// the JSON pointer and the pixel count, and passes again after --update. Built by
// tests/checks.cmake (not a case: `fovea test tests/golden/*/` runs the cases).
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/packet.hpp"
#include "tests/cli/run_process.hpp"
#include "tests/cli/temp_dir.hpp"

namespace fovea {
namespace {

namespace fs = std::filesystem;

const fs::path kCase = fs::path(FOVEA_SOURCE_DIR) / "tests/golden/gray_morph";

std::vector<std::string> read_lines(const fs::path& p) {
  std::ifstream in(p);
  std::vector<std::string> v;
  for (std::string l; std::getline(in, l);) v.push_back(l);
  return v;
}

void write_lines(const fs::path& p, const std::vector<std::string>& lines) {
  std::ofstream out(p);
  for (const auto& l : lines) out << l << "\n";
}

// Rewrites line `number` (from 1) of a JSON-lines file with `edit` applied to its value.
template <class Edit>
void edit_json_line(const fs::path& p, size_t number, Edit edit) {
  auto lines = read_lines(p);
  ASSERT_GE(lines.size(), number);
  json value = json::parse(lines[number - 1]);
  edit(value);
  lines[number - 1] = value.dump();
  write_lines(p, lines);
}

// A copy of the gray_morph case in a temporary folder. Its graph.json includes the original, so
// the image folder still resolves against tests/golden/gray_morph/ (DESIGN §4).
class CopiedCase : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = tmp_.path() / "gray_morph";
    fs::create_directories(dir_);
    fs::copy(kCase / "expected", dir_ / "expected", fs::copy_options::recursive);
    fs::copy_file(kCase / "case.json", dir_ / "case.json");
    json graph = {{"fovea", 1}, {"include", {(kCase / "graph.json").string()}}};
    std::ofstream(dir_ / "graph.json") << graph.dump(2) << "\n";
  }

  test::ProcessResult fovea_test(bool update = false) {
    std::vector<std::string> args{"test", dir_.string()};
    if (update) args.emplace_back("--update");
    auto r = test::run_fovea(args);
    EXPECT_TRUE(r.exited()) << "killed by signal " << r.signal << "\n" << r.out;
    return r;
  }
  static bool has(const std::string& out, const std::string& what) { return out.find(what) != std::string::npos; }

  test::TempDir tmp_{"fovea-golden"};
  fs::path dir_;
};

TEST_F(CopiedCase, UnalteredCopyPasses) {
  auto r = fovea_test();
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_TRUE(has(r.out, "PASS gray_morph")) << r.out;
  EXPECT_TRUE(has(r.out, "1 passed, 0 failed")) << r.out;
}

TEST_F(CopiedCase, AlteredJsonLineAndPixelFailWithADiffUntilUpdated) {
  // Line 2 of packets.jsonl is the gray image of wave 0: {"node":"gray",...,"value":{..."width":160}}.
  fs::path jsonl = dir_ / "expected/packets.jsonl";
  edit_json_line(jsonl, 2, [](json& line) {
    ASSERT_EQ(line["node"], "gray");
    ASSERT_EQ(line["value"]["width"], 160);
    line["value"]["width"] = 161;
  });

  // One channel value of one pixel of open/0002.png, by 40.
  fs::path png = dir_ / "expected/open/0002.png";
  cv::Mat img = cv::imread(png.string(), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(img.empty());
  ASSERT_EQ(img.type(), CV_8UC1);
  uchar& px = img.at<uchar>(20, 10);  // y = 20, x = 10
  px = static_cast<uchar>(px < 128 ? px + 40 : px - 40);
  ASSERT_TRUE(cv::imwrite(png.string(), img));

  auto r = fovea_test();
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "FAIL gray_morph: outputs differ")) << r.out;
  EXPECT_TRUE(has(r.out, "packets.jsonl:2: /value/width: expected 161, got 160")) << r.out;
  EXPECT_TRUE(has(r.out, "open/0002.png: 1 pixel values differ by more than 0 (largest 40 at x=10, y=20)")) << r.out;
  EXPECT_TRUE(has(r.out, "0 passed, 1 failed")) << r.out;

  auto u = fovea_test(/*update=*/true);
  EXPECT_EQ(u.exit_code, 0) << u.out;
  EXPECT_TRUE(has(u.out, "UPDATED gray_morph")) << u.out;
  EXPECT_EQ(json::parse(read_lines(jsonl)[1])["value"]["width"], 160);

  auto again = fovea_test();
  EXPECT_EQ(again.exit_code, 0) << again.out;
  EXPECT_TRUE(has(again.out, "PASS gray_morph")) << again.out;
}

TEST_F(CopiedCase, NumbersWithinTheToleranceStillPass) {
  // Line 5 is the first line of wave 1, stamp 1/30 s; case.json allows 1e-9.
  fs::path jsonl = dir_ / "expected/packets.jsonl";
  edit_json_line(jsonl, 5, [](json& line) {
    ASSERT_EQ(line["seq"], 1);
    line["stamp"] = line["stamp"].get<double>() + 1e-12;
  });
  auto r = fovea_test();
  EXPECT_EQ(r.exit_code, 0) << r.out;

  edit_json_line(jsonl, 5, [](json& line) { line["stamp"] = line["stamp"].get<double>() + 1e-6; });
  r = fovea_test();
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "packets.jsonl:5: /stamp: expected ")) << r.out;
  EXPECT_TRUE(has(r.out, "(tolerance 1e-09)")) << r.out;
}

TEST_F(CopiedCase, MissingAndExtraFilesAreNamed) {
  fs::remove(dir_ / "expected/close/0004.png");
  std::ofstream(dir_ / "expected/stale.jsonl") << "{}\n";
  auto r = fovea_test();
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_TRUE(has(r.out, "close/0004.png: written, but not in expected/")) << r.out;
  EXPECT_TRUE(has(r.out, "stale.jsonl: expected, but the graph did not write it")) << r.out;
}

}  // namespace
}  // namespace fovea
