// `fovea eval-recognition`, the smoke version of the table-1 benchmark that CI runs: one seeded
// run per speed, the same numbers on every run, objects in view in every run, and the
// recognition pipeline finding some of them. The full benchmark (160 runs per speed) is
// `tools/dev bench`.
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/cli/run_process.hpp"
#include "tests/cli/temp_dir.hpp"

namespace fovea::testing {
namespace {

struct Row {
  double speed = 0, rate = 0;
  long runs = 0, frames = 0, in_view = 0, recognised = 0, false_count = 0;
  long whole = 0, whole_recognised = 0;  // seen whole and clear; of those recognised
};

std::vector<Row> rows(const std::string& out) {
  static const std::regex line(
      R"(speed=([0-9.]+) runs=(\d+) frames=(\d+) in_view=(\d+) recognised=(\d+) rate=([0-9.]+) whole=(\d+) )"
      R"(whole_recognised=(\d+) whole_rate=[0-9.]+ false=(\d+) ms_per_frame=[0-9.]+)");
  std::vector<Row> r;
  std::istringstream in(out);
  for (std::string l; std::getline(in, l);) {
    std::smatch m;
    if (!std::regex_match(l, m, line)) continue;
    r.push_back({std::stod(m[1]), std::stod(m[6]), std::stol(m[2]), std::stol(m[3]), std::stol(m[4]), std::stol(m[5]),
                 std::stol(m[9]), std::stol(m[7]), std::stol(m[8])});
  }
  return r;
}

TEST(EvalRecognition, SmokeRunIsDeterministicAndFindsTheObjects) {
  test::TempDir dir("fovea-eval-recognition");
  const std::vector<std::string> args{"eval-recognition",
                                      "--graph",
                                      test::source_path("graphs/behaviours/recognize.json"),
                                      "--runs",
                                      "1",
                                      "--speeds",
                                      "0,0.3",
                                      "--out",
                                      dir.path().string(),
                                      "-q"};
  auto a = test::run_fovea(args, test::Streams::separate);
  ASSERT_EQ(a.exit_code, 0) << a.out << a.err;
  auto r = rows(a.out);
  ASSERT_EQ(r.size(), 2u) << a.out;
  for (const auto& row : r) {
    EXPECT_EQ(row.runs, 1);
    EXPECT_EQ(row.frames, 100);  // 10 s at 10 Hz
    EXPECT_GE(row.in_view, 1) << "every run has objects in view";
    // The pipeline recognises objects at every speed, and the restrictive classifier names
    // nothing wrongly (3 and 4 of 5 objects, no false classification, with the tuned colour table
    // and model base). The rates are the full benchmark's business (tools/dev bench, docs/table-1.md).
    EXPECT_GE(row.recognised, 1) << a.out;
    EXPECT_EQ(row.false_count, 0) << a.out;
    EXPECT_LE(row.whole, row.in_view);
    EXPECT_LE(row.whole_recognised, row.whole);
    EXPECT_LE(row.whole_recognised, row.recognised);
  }
  // Another evaluation's half-written output in the same --out (the benchmark split over two
  // processes): each process works in a folder of its own and removes it when done.
  const auto foreign = dir.path() / "objects.jsonl";
  { std::ofstream(foreign) << R"({"port":"objects","value":[{"bbox":[1,)"; }
  auto b = test::run_fovea(args, test::Streams::separate);
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_TRUE(std::filesystem::exists(foreign)) << "another process's file is left alone";
  for (const auto& e : std::filesystem::directory_iterator(dir.path()))
    EXPECT_EQ(e.path(), foreign) << "the run's own folder is removed";
  auto r2 = rows(b.out);
  ASSERT_EQ(r2.size(), 2u);
  for (size_t i = 0; i < r.size(); ++i) {
    EXPECT_EQ(r2[i].recognised, r[i].recognised);
    EXPECT_EQ(r2[i].in_view, r[i].in_view);
    EXPECT_EQ(r2[i].false_count, r[i].false_count);
    EXPECT_EQ(r2[i].whole_recognised, r[i].whole_recognised);
  }
}

TEST(EvalRecognition, AMissingGraphIsAUsageError) {
  auto r = test::run_fovea({"eval-recognition", "--graph", "/nonexistent/graph.json"});
  EXPECT_EQ(r.exit_code, 2) << r.out;
}

}  // namespace
}  // namespace fovea::testing
