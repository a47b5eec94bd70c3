// graphs/office_goal.json end to end with `fovea sim`: the simulated B21 with PTU, base, laser and
// motion control drives from the office through the door into the lab, without touching
// anything, and `fovea sim` writes its map picture and events.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "engine/types.hpp"
#include "tests/cli/run_process.hpp"
#include "tests/cli/temp_dir.hpp"

namespace fovea::testing {
namespace {

namespace fs = std::filesystem;

std::vector<json> events_of(const fs::path& file) {
  std::vector<json> events;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);) events.push_back(json::parse(line));
  return events;
}

TEST(OfficeGoal, TheRobotDrivesThroughTheDoorToTheGoal) {
  test::TempDir dir("fovea-office-goal");
  auto r = test::run_process({test::fovea_bin(), "sim", test::source_path("graphs/scenarios/office.json"),
                              test::source_path("graphs/office_goal.json"), "--out", dir.path().string(), "--seconds",
                              "20", "-q"});
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_GT(fs::file_size(dir.path() / "map.png"), 1000u);
  EXPECT_TRUE(fs::exists(dir.path() / "frames" / "cam" / "image_00000.png"));

  std::vector<json> events = events_of(dir.path() / "events.jsonl");
  auto named = [&](const std::string& name) {
    std::vector<json> out;
    for (const auto& e : events)
      if (e["event"] == name) out.push_back(e);
    return out;
  };
  auto reached = named("goal.reached");
  ASSERT_EQ(reached.size(), 1u) << "events: " << events.size();
  EXPECT_EQ(reached[0]["node"], "motion");
  EXPECT_LT(reached[0]["payload"]["distance"].get<double>(), 0.1 + 1e-9);
  EXPECT_DOUBLE_EQ(reached[0]["payload"]["x"].get<double>(), 10.4);  // the lab, behind the door at x = 8
  EXPECT_TRUE(named("sim.collision").empty()) << named("sim.collision").front().dump();
  EXPECT_TRUE(named("motion.no_path").empty());
  EXPECT_TRUE(named("base.stalled").empty());
  EXPECT_TRUE(named("node.error").empty());
  // The base was driven by motion control, not by the scenario's script: once the goal is reached
  // it is commanded to stand (motion.control sends v = w = 0), so no deadline passes for it.
  for (const auto& e : named("command.timeout")) EXPECT_NE(e["node"], "base") << e.dump();
}

}  // namespace
}  // namespace fovea::testing
