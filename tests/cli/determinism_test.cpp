// `fovea run --deterministic` at different thread counts gives the same outputs byte for byte
// (DESIGN §5), over the real sample images: two sources at different rates, parallel branches in
// each wave, JSON-lines sinks on stdout (where the waves of both sources meet, in order) and
// image and JSON-lines files under ${out}.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "engine/packet.hpp"
#include "tests/cli/run_process.hpp"
#include "tests/cli/temp_dir.hpp"

namespace fovea {
namespace {

namespace fs = std::filesystem;

const fs::path kGraph = fs::path(FOVEA_SOURCE_DIR) / "tests/cli/data/determinism.json";

struct RunOutput {
  std::string stdout_text;
  std::map<std::string, std::string> files;  // relative path → contents
};

std::string read_all(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

RunOutput run_with_threads(int threads) {
  test::TempDir tmp("fovea-determinism");
  const fs::path& out = tmp.path();
  auto r = test::run_fovea({"run", kGraph.string(), "--deterministic", "--threads", std::to_string(threads), "-q",
                            "--arg", "out=" + out.string()},
                           test::Streams::separate);
  EXPECT_TRUE(r.exited()) << "killed by signal " << r.signal;
  EXPECT_EQ(r.exit_code, 0) << r.err;
  RunOutput run{r.out, {}};
  for (const auto& e : fs::recursive_directory_iterator(out))
    if (e.is_regular_file()) run.files[fs::relative(e.path(), out).generic_string()] = read_all(e.path());
  return run;
}

std::vector<json> json_lines(const std::string& text) {
  std::vector<json> v;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) v.push_back(json::parse(l));
  return v;
}

TEST(Determinism, SameBytesAtOneTwoAndFourThreads) {
  RunOutput one = run_with_threads(1), two = run_with_threads(2), four = run_with_threads(4);
  ASSERT_FALSE(one.stdout_text.empty());
  EXPECT_EQ(one.stdout_text, two.stdout_text);
  EXPECT_EQ(one.stdout_text, four.stdout_text);
  // 5 images × (4 lines of cam_a's sink + 3 of cam_b's), 5 + 5 images and b.jsonl in ${out}.
  EXPECT_EQ(json_lines(one.stdout_text).size(), 35U);
  EXPECT_EQ(one.files.size(), 11U);
  ASSERT_EQ(one.files.size(), two.files.size());
  for (const auto& [name, bytes] : one.files) {
    ASSERT_TRUE(two.files.contains(name)) << name;
    EXPECT_TRUE(bytes == two.files[name]) << name << " differs between --threads 1 and 2";
    EXPECT_TRUE(bytes == four.files[name]) << name << " differs between --threads 1 and 4";
  }
}

TEST(Determinism, WavesAreOrderedByStampThenSourceId) {
  auto lines = json_lines(run_with_threads(2).stdout_text);
  ASSERT_FALSE(lines.empty());
  std::map<std::string, int64_t> last_seq;
  for (size_t i = 1; i < lines.size(); ++i) {
    double s0 = lines[i - 1]["stamp"], s1 = lines[i]["stamp"];
    std::string src0 = lines[i - 1]["source"], src1 = lines[i]["source"];
    EXPECT_TRUE(s0 < s1 || (s0 == s1 && src0 <= src1)) << "line " << i + 1 << " comes before line " << i;
  }
  for (const auto& l : lines) {
    int64_t seq = l["seq"];
    auto [it, fresh] = last_seq.try_emplace(l["source"], seq);
    EXPECT_TRUE(fresh || it->second <= seq);
    it->second = seq;
  }
  // cam_a runs at the default 30 Hz of the virtual clock, cam_b at its `rate` of 10 Hz: at 0 s and
  // at 0.1 s both have a frame, and cam_a's wave goes first.
  EXPECT_EQ(last_seq.at("cam_a"), 4);
  EXPECT_EQ(last_seq.at("cam_b"), 4);
  EXPECT_EQ(lines[3]["source"], "cam_a");
  EXPECT_EQ(lines[4]["source"], "cam_b");
  EXPECT_EQ(lines[4]["stamp"], 0.0);
}

}  // namespace
}  // namespace fovea
