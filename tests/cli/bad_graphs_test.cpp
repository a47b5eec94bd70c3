// `fovea validate` on every malformed graph in tests/data/bad_graphs/: exit code 2 (never a crash),
// and each problem expected.json lists is reported with its JSON pointer and sentence, and nothing
// else is (each file holds one fault, many_faults.json several).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "engine/packet.hpp"
#include "tests/cli/run_process.hpp"

namespace fovea {
namespace {

namespace fs = std::filesystem;

const fs::path kBadGraphs = fs::path(FOVEA_SOURCE_DIR) / "tests/data/bad_graphs";

// The malformed graphs: top-level *.json except expected.json (parts/ holds include helpers).
std::vector<std::string> bad_graph_files() {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(kBadGraphs))
    if (e.is_regular_file() && e.path().extension() == ".json" && e.path().filename() != "expected.json")
      files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  return files;
}

json expected_problems() {
  std::ifstream in(kBadGraphs / "expected.json");
  return json::parse(in);
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);)
    if (!l.empty()) lines.push_back(l);
  return lines;
}

class BadGraph : public ::testing::TestWithParam<std::string> {};

TEST_P(BadGraph, ValidateReportsEveryExpectedProblem) {
  const std::string file = GetParam();
  json expected = expected_problems();
  ASSERT_TRUE(expected.contains(file)) << file << " has no entry in expected.json";
  auto r = test::run_fovea({"validate", (kBadGraphs / file).string()});
  ASSERT_TRUE(r.exited()) << "fovea validate was killed by signal " << r.signal << "\n" << r.out;
  EXPECT_EQ(r.exit_code, 2) << r.out;

  // Diagnostic lines, without the "N problems" summary.
  std::vector<std::string> diagnostics;
  static const std::regex summary(R"(^\d+ problems$)");
  for (const auto& l : lines_of(r.out))
    if (!std::regex_match(l, summary)) diagnostics.push_back(l);

  for (const auto& want : expected[file]) {
    std::string pointer = want.value("pointer", ""), contains = want.at("contains"), in_file = want.value("file", "");
    bool found = false;
    for (const auto& l : diagnostics)
      found = found || ((pointer.empty() || l.find(": " + pointer + ": ") != std::string::npos) &&
                        l.find(contains) != std::string::npos && l.find(in_file) != std::string::npos);
    EXPECT_TRUE(found) << "expected a line with pointer \"" << pointer << "\" and \"" << contains
                       << "\"; fovea validate wrote:\n"
                       << r.out;
  }
  // One fault per file: no problem beyond the expected ones (and so no cascade of follow-ups).
  EXPECT_EQ(diagnostics.size(), expected[file].size()) << r.out;
  if (expected[file].size() > 1) {
    EXPECT_NE(r.out.find(std::to_string(expected[file].size()) + " problems"), std::string::npos) << r.out;
  }
}

INSTANTIATE_TEST_SUITE_P(Files, BadGraph, ::testing::ValuesIn(bad_graph_files()),
                         [](const ::testing::TestParamInfo<std::string>& param) {
                           return fs::path(param.param).stem().string();
                         });

TEST(BadGraphs, ExpectedJsonCoversEveryFileAndNoMore) {
  json expected = expected_problems();
  std::set<std::string> files;
  for (const auto& f : bad_graph_files()) files.insert(f);
  for (const auto& f : files) EXPECT_TRUE(expected.contains(f)) << f << " is missing from expected.json";
  for (const auto& [f, problems] : expected.items()) {
    EXPECT_TRUE(files.contains(f)) << "expected.json names " << f << ", which is not in " << kBadGraphs;
    ASSERT_TRUE(problems.is_array() && !problems.empty()) << f << ": expected a non-empty list of problems";
    for (const auto& p : problems) EXPECT_TRUE(p.contains("contains") && p["contains"].is_string()) << f << ": " << p;
  }
  EXPECT_GE(files.size(), 18U);
}

TEST(BadGraphs, ValidateOfAMissingFileIsAnInputError) {
  auto r = test::run_fovea({"validate", (kBadGraphs / "no_such_graph.json").string()});
  ASSERT_TRUE(r.exited()) << r.out;
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("no such file"), std::string::npos) << r.out;
}

TEST(BadGraphs, GoodGraphValidatesWithExitZero) {
  auto r = test::run_fovea({"validate", (fs::path(FOVEA_SOURCE_DIR) / "graphs/demo.json").string()});
  ASSERT_TRUE(r.exited()) << r.out;
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find(": ok ("), std::string::npos) << r.out;
}

}  // namespace
}  // namespace fovea
