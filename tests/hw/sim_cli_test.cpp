// `fovea sim` end to end: it writes frames, events and a map; the same scenario and seed give
// byte-identical output across two runs and across --threads 1 / 2, a different seed does not;
// a bad scenario file is an error naming the file and position, not a crash.
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <gtest/gtest.h>

#include "tests/cli/run_process.hpp"
#include "tests/cli/temp_dir.hpp"

namespace fovea::testing {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every file under dir (relative path → bytes), except the wall-clock statistics.
std::map<std::string, std::string> outputs(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename() != "stats.json")
      files[fs::relative(e.path(), dir).string()] = slurp(e.path());
  return files;
}

test::ProcessResult sim(const fs::path& out, const std::vector<std::string>& extra) {
  std::vector<std::string> argv{test::fovea_bin(),
                                "sim",
                                test::source_path("graphs/scenarios/office.json"),
                                test::source_path("graphs/sim_demo.json"),
                                "--out",
                                out.string(),
                                "-q"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return test::run_process(argv);
}

TEST(SimCli, WritesFramesEventsAndMap) {
  test::TempDir dir("fovea-sim");
  auto r = sim(dir.path(), {"--seconds", "0.5"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  // 10 Hz stereo for 0.5 s: waves at 0.0 … 0.4.
  for (int i = 0; i < 5; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "image_%05d.png", i);
    EXPECT_TRUE(fs::exists(dir.path() / "frames" / "cam" / name)) << name;
    std::snprintf(name, sizeof name, "right_%05d.png", i);
    EXPECT_TRUE(fs::exists(dir.path() / "frames" / "cam" / name)) << name;
  }
  EXPECT_FALSE(fs::exists(dir.path() / "frames" / "cam" / "image_00005.png"));
  EXPECT_GT(fs::file_size(dir.path() / "map.png"), 1000u);
  EXPECT_TRUE(fs::exists(dir.path() / "packets.jsonl"));  // the graph's ${out} is the run's folder
  EXPECT_TRUE(fs::exists(dir.path() / "events.jsonl"));
}

TEST(SimCli, SameSeedSameBytesAtAnyThreadCount) {
  test::TempDir a("fovea-sim-a"), b("fovea-sim-b"), c("fovea-sim-c"), d("fovea-sim-d");
  // 12.5 s would be slow in a Debug/ASan build; 1.2 s covers frames, pose changes and events.
  const std::vector<std::string> args{"--seconds", "1.2"};
  auto one = args, two = args;
  one.insert(one.end(), {"--threads", "1"});
  two.insert(two.end(), {"--threads", "2"});
  ASSERT_EQ(sim(a.path(), one).exit_code, 0);
  ASSERT_EQ(sim(b.path(), one).exit_code, 0);
  ASSERT_EQ(sim(c.path(), two).exit_code, 0);
  auto oa = outputs(a.path()), ob = outputs(b.path()), oc = outputs(c.path());
  ASSERT_GE(oa.size(), 24u + 3u);  // 12 stereo waves, events, map, packets
  EXPECT_EQ(oa, ob) << "two runs differ";
  EXPECT_EQ(oa, oc) << "--threads 1 and --threads 2 differ";
  // The frames change over time (the robot moves), and another seed gives other noise.
  EXPECT_NE(oa["frames/cam/image_00000.png"], oa["frames/cam/image_00011.png"]);
  auto more = args;
  more.insert(more.end(), {"--seed", "99"});
  ASSERT_EQ(sim(d.path(), more).exit_code, 0);
  auto od = outputs(d.path());
  EXPECT_NE(oa["frames/cam/image_00003.png"], od["frames/cam/image_00003.png"]);
}

TEST(SimCli, BadScenarioIsReportedWithPosition) {
  test::TempDir dir("fovea-sim-bad");
  fs::path bad = dir.path() / "bad.json";
  std::ofstream(bad) << "{\"fovea_scenario\": 1,\n \"name\": \"x\"\n \"world\": {}}\n";
  auto r = test::run_process({test::fovea_bin(), "sim", bad.string(), test::source_path("graphs/sim_demo.json"),
                              "--out", (dir.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(bad.string() + ":3:"), std::string::npos) << r.out;

  fs::path wrong = dir.path() / "wrong.json";
  std::ofstream(wrong)
      << R"({"fovea_scenario": 1, "name": "x", "world": {"objects": [{"type": "sofa", "pos": [0, 0]}]}})";
  r = test::run_process({test::fovea_bin(), "sim", wrong.string(), test::source_path("graphs/sim_demo.json"), "--out",
                         (dir.path() / "o").string()});
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("/world/objects/0/type"), std::string::npos) << r.out;
}

TEST(SimCli, Help) {
  auto r = test::run_process({test::fovea_bin(), "sim", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  for (const char* word : {"scenario", "graph", "--out", "--seconds", "--seed", "--threads"})
    EXPECT_NE(r.out.find(word), std::string::npos) << word << "\n" << r.out;
}

}  // namespace
}  // namespace fovea::testing
