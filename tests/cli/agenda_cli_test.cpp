// `fovea agenda TASKNETS --scenario S`: the sequencer with the engine and the simulator from the
// command line (tools/cmd_agenda.cpp): figure 19 runs to success with its trace as progress, and
// bad input gets exit 2 with a message that names what is wrong.
#include <gtest/gtest.h>

#include "tests/cli/run_process.hpp"

namespace fovea::test {
namespace {

std::vector<std::string> goto_args(std::vector<std::string> extra) {
  std::vector<std::string> args{"agenda",
                                source_path("graphs/tasknets/orders.rap"),
                                source_path("tests/data/sequencer/goto_object_sim.rap"),
                                "--scenario",
                                source_path("tests/data/sequencer/goto_object_sim.json"),
                                "--root",
                                FOVEA_SOURCE_DIR};
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

TEST(AgendaCli, Figure19RunsInTheSimulator) {
  ProcessResult r = run_fovea(goto_args({"--entry", "(goto-red-ball 0.5)"}));
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("command   activate call=4 (move-to-object-blind obj-1 0.5)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\n; (goto-red-ball 0.5) succeeded\n; stopped at 4.200 s\n"), std::string::npos) << r.out;
}

TEST(AgendaCli, AFailedEntryExitsOneWithTheReason) {
  // No (object ...) fact for obj-9: goto-object has no applicable method.
  ProcessResult r = run_fovea(goto_args({"--entry", "(goto-object obj-9)", "--quiet", "--until", "20"}));
  EXPECT_EQ(r.exit_code, 1) << r.out;
  EXPECT_EQ(r.out.find("command"), std::string::npos) << "--quiet prints the summary only";
  EXPECT_NE(r.out.find("; (goto-object obj-9) failed -- no method's context matches"), std::string::npos) << r.out;
}

TEST(AgendaCli, SpokenOrdersAreHeardAndAnswered) {
  // tests/data/sequencer/heard_orders.txt: "dance with me" at 0.3 s, "follow me" at 1.5 s.
  ProcessResult r = run_fovea(
      goto_args({"--heard", source_path("tests/data/sequencer/heard_orders.txt"), "--until", "3", "--quiet"}));
  EXPECT_EQ(r.exit_code, 1) << r.out;  // one was no order, and follow-me is still running
  EXPECT_NE(r.out.find("; heard \"dance with me\": not an order -- word 1 \"dance\": expected"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("; heard \"follow me\": (follow-me) running"), std::string::npos) << r.out;
  r = run_fovea(goto_args({"--heard", source_path("tests/data/sequencer/goto_object_sim.rap")}));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("goto_object_sim.rap:"), std::string::npos) << r.out;
}

TEST(AgendaCli, BadInputIsNamed) {
  ProcessResult r = run_fovea(goto_args({}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("nothing to do: give --order"), std::string::npos) << r.out;
  r = run_fovea(goto_args({"--order", "bring all blue cylinders from stock 1"}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("--order \"bring all blue cylinders from stock 1\": at the end: "), std::string::npos) << r.out;
  r = run_fovea(goto_args({"--entry", "(no-such-rap 1)"}));
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("no-such-rap"), std::string::npos) << r.out;
  r = run_fovea({"agenda", source_path("tests/fuzz/corpus/fuzz_tasknet/unknown_skill.rap"), "--scenario",
                 source_path("tests/data/sequencer/goto_object_sim.json"), "--root", FOVEA_SOURCE_DIR, "--entry",
                 "(x)"});
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("unknown_skill.rap:"), std::string::npos) << r.out;
  r = run_fovea({"agenda", "--help"});
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--scenario"), std::string::npos);
  EXPECT_NE(r.out.find("Exit codes"), std::string::npos);
}

}  // namespace
}  // namespace fovea::test
