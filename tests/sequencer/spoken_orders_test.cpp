// Spoken orders (issue 8, "Orders and speech"): speech.heard text becomes an agenda entry by the
// order grammar; one that does not parse, or that no task net implements, is answered aloud
// through the say skill. In the simulator, hw.speech of graphs/behaviours/robot.json hears a
// speech.script (`--heard`) and says the answers and the task nets' (say ...) steps.

#include <gtest/gtest.h>

#include "sequencer/agenda_session.hpp"
#include "sequencer/spoken_orders.hpp"
#include "sequencer_test_support.hpp"

namespace fovea::seq {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = FOVEA_SOURCE_DIR;

AgendaEvent heard(const std::string& text) { return {kSpeechHeard, {{"text", text}, {"from", "input"}}, "", 0}; }

class SpokenOrders : public ::testing::Test {
 protected:
  void SetUp() override {
    Diagnostics errors;
    skills = SkillCatalog::load_dir(kRoot / "skills", errors);
    for (const Diagnostic& d : errors) ADD_FAILURE() << format(d);
    raps.load_file((kRoot / "graphs/tasknets/orders.rap").string(), skills);
    agenda = std::make_unique<Agenda>(raps, skills, kb);
  }
  SkillCatalog skills;
  TaskNetLibrary raps;
  KnowledgeBase kb;
  std::unique_ptr<Agenda> agenda;
};

TEST_F(SpokenOrders, AnOrderBecomesAnEntry) {
  const auto orders = add_spoken_orders(*agenda, {heard("Please search red balls."), {"object.found", {}, "", 0}});
  ASSERT_EQ(orders.size(), 1u) << "only speech.heard events are orders";
  EXPECT_EQ(orders[0].entry, "(search-objects all ball red)");
  EXPECT_TRUE(orders[0].error.empty()) << orders[0].error;
  ASSERT_GT(orders[0].task, 0);
  EXPECT_EQ(orders[0].answer, 0);
  agenda->step(0, {});
  EXPECT_EQ(agenda->state(orders[0].task), TaskState::running);
}

TEST_F(SpokenOrders, WhatIsNotAnOrderIsAnsweredWithWhatWasExpected) {
  const auto orders = add_spoken_orders(*agenda, {heard("bring the red ball from stock 1"), heard("")});
  ASSERT_EQ(orders.size(), 2u);
  for (const SpokenOrder& o : orders) {
    EXPECT_EQ(o.task, 0) << o.text;
    EXPECT_NE(o.error.find("expected"), std::string::npos) << o.error;
    ASSERT_GT(o.answer, 0) << o.text;
    EXPECT_EQ(o.answer_entry.rfind("(say \"Sorry, I did not understand: ", 0), 0u) << o.answer_entry;
  }
  EXPECT_NE(orders[0].error.find("\"to\""), std::string::npos) << orders[0].error;
  const auto commands = agenda->step(0, {});
  ASSERT_EQ(commands.size(), 2u);
  EXPECT_EQ(commands[0].skill, "say");
}

TEST_F(SpokenOrders, AnOrderWithoutATaskNetIsAnsweredToo) {
  TaskNetLibrary none;
  Agenda bare(none, skills, kb);
  const auto orders = add_spoken_orders(bare, {heard("follow me")});
  ASSERT_EQ(orders.size(), 1u);
  EXPECT_EQ(orders[0].task, 0);
  EXPECT_NE(orders[0].error.find("follow-me"), std::string::npos) << orders[0].error;
  EXPECT_GT(orders[0].answer, 0);
}

// The robot in the simulator hears "dance with me" at 0.3 s and "follow me" at 1.5 s
// (tests/data/sequencer/heard_orders.txt): it answers the first aloud, then runs follow-me,
// whose first step says "Please stand in front of me." and whose second starts startup-person.
TEST(SpokenOrdersSim, TheRobotHearsAnswersAndSays) {
  SessionOptions o;
  o.root = kRoot;
  o.scenario = kRoot / "tests/data/sequencer/goto_object_sim.json";
  o.tasknets = {kRoot / "graphs/tasknets/orders.rap"};
  o.heard = kRoot / "tests/data/sequencer/heard_orders.txt";
  Diagnostics errors;
  auto session = AgendaSession::open(o, errors);
  for (const Diagnostic& d : errors) ADD_FAILURE() << format(d);
  ASSERT_TRUE(session);
  const double end = session->run(3.0);
  const Trace& trace = session->agenda().trace();
  EXPECT_GE(end, 2.9) << trace.str();

  const auto& spoken = session->spoken();
  ASSERT_EQ(spoken.size(), 2u) << trace.str();
  EXPECT_EQ(spoken[0].text, "dance with me");
  EXPECT_EQ(spoken[0].task, 0);
  ASSERT_GT(spoken[0].answer, 0);
  EXPECT_EQ(session->agenda().state(spoken[0].answer), TaskState::succeeded) << trace.str();
  EXPECT_EQ(spoken[1].entry, "(follow-me)");
  ASSERT_GT(spoken[1].task, 0);
  EXPECT_EQ(session->agenda().state(spoken[1].task), TaskState::running) << trace.str();

  EXPECT_EQ(trace.lines_containing("event     speech.heard").size(), 2u) << trace.str();
  // Each sentence is said by hw.speech (output none in the simulator: events only) and ends its say.
  const auto said = trace.lines_containing("event     speech.said skill=say");
  ASSERT_EQ(said.size(), 2u) << trace.str();
  EXPECT_NE(said[0].find("Sorry, I did not understand: word 1 \\\"dance\\\""), std::string::npos) << said[0];
  EXPECT_NE(said[1].find("Please stand in front of me."), std::string::npos) << said[1];
  EXPECT_EQ(trace.lines_containing("activate call=3 (startup-person)").size(), 1u) << trace.str();
}

TEST(SpokenOrdersSim, HeardNeedsASpeechNodeAndAReadableScript) {
  SessionOptions o;
  o.root = kRoot;
  o.scenario = kRoot / "tests/data/sequencer/goto_object_sim.json";
  o.heard = kRoot / "tests/data/sequencer/no_such_script.txt";
  Diagnostics errors;
  EXPECT_FALSE(AgendaSession::open(o, errors));
  ASSERT_FALSE(errors.empty());
  EXPECT_NE(format(errors.front()).find("cannot read"), std::string::npos) << format(errors.front());
}

TEST(AgendaSessionOpen, OneSessionPerWorldName) {
  SessionOptions o;
  o.root = kRoot;
  o.scenario = kRoot / "tests/data/sequencer/goto_object_sim.json";
  Diagnostics errors;
  auto first = AgendaSession::open(o, errors);
  ASSERT_TRUE(first);
  EXPECT_FALSE(AgendaSession::open(o, errors));
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("\"sim\" is open already"), std::string::npos) << errors[0].message;
  first.reset();
  errors.clear();
  EXPECT_TRUE(AgendaSession::open(o, errors)) << "closing a session frees its world name";
}

}  // namespace
}  // namespace fovea::seq
