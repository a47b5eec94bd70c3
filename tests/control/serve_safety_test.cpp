// Killing `fovea serve` while motion control drives the simulated base: SIGTERM leaves the base
// commanded to stop (DESIGN §11). The base's command journal is the witness: every command the
// device got, in order, written as it is sent. The test waits on the journal with inotify (the
// process is paced by its own clock; the test never sleeps).
#include <poll.h>
#include <sys/inotify.h>
#include <unistd.h>

#include <fstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/temp_dir.hpp"
#include "tests/control/serve_process.hpp"

namespace fovea::test {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

std::vector<json> journal_lines(const fs::path& file) {
  std::vector<json> lines;
  std::ifstream in(file);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(json::parse(line));
  return lines;
}

// Blocks until `pred(journal)` holds, woken by inotify whenever the folder changes; false after
// `timeout` (a guard against a hang, not a clock the test relies on).
bool wait_for_journal(const fs::path& file, const std::function<bool(const std::vector<json>&)>& pred,
                      std::chrono::seconds timeout) {
  int fd = inotify_init1(IN_CLOEXEC | IN_NONBLOCK);
  if (fd < 0) return false;
  inotify_add_watch(fd, file.parent_path().c_str(), IN_MODIFY | IN_CREATE);
  auto deadline = std::chrono::steady_clock::now() + timeout;
  bool ok = false;
  while (!(ok = pred(journal_lines(file)))) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{fd, POLLIN, 0};
    if (poll(&p, 1, static_cast<int>(left.count())) > 0) {
      char buf[4096];
      while (read(fd, buf, sizeof buf) > 0) {
      }
    }
  }
  close(fd);
  return ok;
}

TEST(ServeSafety, SigtermWhileTheBaseMovesLeavesItCommandedToStop) {
  TempDir dir("fovea-serve-safety");
  const fs::path journal = dir.path() / "journal.jsonl";
  const std::string scenario = std::string(FOVEA_SOURCE_DIR) + "/graphs/scenarios/office.json";
  json graph = {
      {"fovea", 1},
      {"name", "serve-safety"},
      {"nodes",
       {{"base", {{"type", "hw.base"}, {"params", {{"scenario", scenario}, {"journal", journal.string()}}}}},
        {"laser", {{"type", "hw.laser"}, {"params", {{"scenario", scenario}}}}},
        {"motion",
         {{"type", "motion.control"},
          {"params",
           {{"robot", std::string(FOVEA_SOURCE_DIR) + "/graphs/robots/b21.json"},
            {"goal", {{"kind", "point"}, {"x", 10.4}, {"y", 3.6}}}}}}}}},
      {"edges", json::parse(R"([["base.odom", "laser.base"], ["laser.scan", "motion.scan"],
                                ["base.odom", "motion.odom"], ["motion.cmd", "base.cmd"]])")}};
  const fs::path graph_file = dir.path() / "graph.json";
  std::ofstream(graph_file) << graph.dump(2);

  ServeProcess server({graph_file.string(), "--socket", (dir.path() / "ctl.sock").string()});
  ASSERT_TRUE(server.started()) << server.output();
  auto moving = [](const std::vector<json>& lines) {
    return !lines.empty() && lines.back()["why"] == "cmd" && lines.back()["v"].get<double>() > 0.1;
  };
  ASSERT_TRUE(wait_for_journal(journal, moving, std::chrono::seconds(60)))
      << "the base never got a moving command\n" << server.output();

  EXPECT_EQ(server.terminate(), 0) << server.output();

  std::vector<json> lines = journal_lines(journal);
  ASSERT_GE(lines.size(), 3u);
  // The emergency stop comes first, after the last moving command; nothing moves the base after it.
  auto estop = std::find_if(lines.begin(), lines.end(), [](const json& l) { return l["why"] == "estop"; });
  ASSERT_NE(estop, lines.end()) << "no emergency stop in the journal";
  for (auto it = estop; it != lines.end(); ++it) {
    EXPECT_EQ((*it)["v"].get<double>(), 0) << it->dump();
    EXPECT_EQ((*it)["w"].get<double>(), 0) << it->dump();
  }
  EXPECT_EQ(lines.back()["why"], "shutdown");
  EXPECT_NE(server.output().find("stopped by signal"), std::string::npos) << server.output();
}

}  // namespace
}  // namespace fovea::test
