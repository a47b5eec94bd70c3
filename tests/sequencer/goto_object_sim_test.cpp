// The paper's figure 19 `goto-object` in the simulator against the real vision skills (issue 8,
// done-when 2): AgendaSession runs graphs/behaviours/robot.json on the virtual clock, the skill
// bridge activates search-object, follow-object and move-to-object-blind through the skill
// server, and their events drive the agenda. The trace is a golden file.

#include <gtest/gtest.h>

#include <cstdio>
#include <regex>

#include "sequencer/agenda_session.hpp"
#include "sequencer_test_support.hpp"

namespace fovea::seq {
namespace {

namespace fs = std::filesystem;

const fs::path kRoot = FOVEA_SOURCE_DIR;

std::unique_ptr<AgendaSession> open_session(const fs::path& extra_raps) {
  SessionOptions o;
  o.root = kRoot;
  o.scenario = kRoot / "tests/data/sequencer/goto_object_sim.json";
  o.tasknets = {kRoot / "graphs/tasknets/orders.rap", extra_raps};
  Diagnostics errors;
  auto s = AgendaSession::open(o, errors);
  for (const Diagnostic& d : errors) ADD_FAILURE() << format(d);
  return s;
}

// Payload numbers (image moments, distances) to 4 significant digits: the golden file records
// the behaviour, not the last bits of the renderer's arithmetic in one build type.
std::string rounded(const std::string& text) {
  static const std::regex number(R"(-?\d+\.\d{4,})");
  std::string out;
  auto it = std::sregex_iterator(text.begin(), text.end(), number);
  size_t at = 0;
  for (; it != std::sregex_iterator(); ++it) {
    out += text.substr(at, it->position() - at);
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", std::stod(it->str()));
    out += buf;
    at = it->position() + it->length();
  }
  return out + text.substr(at);
}

class GotoObjectSim : public ::testing::Test {
 protected:
  void SetUp() override {
    session = open_session(kRoot / "tests/data/sequencer/goto_object_sim.rap");
    ASSERT_TRUE(session);
  }
  std::unique_ptr<AgendaSession> session;
};

TEST_F(GotoObjectSim, Figure19RunsAgainstTheVisionSkills) {
  const int id = session->agenda().add(read_one("(goto-red-ball 0.5)"));
  const double end = session->run(80);
  ASSERT_EQ(session->agenda().state(id), TaskState::succeeded)
      << session->agenda().reason(id) << " at " << end << "\n" << session->agenda().trace().str();
  // The red ball found first is the object figure 19 followed, searched again and reached.
  const std::vector<Bindings> told = session->kb().ask(read_one("(object ball ?id red 0.5)"));
  ASSERT_EQ(told.size(), 1u);
  const std::string id_text = told[0].at("?id").str();
  const auto t3 = session->agenda().trace().lines_containing("t3 (move-to-object-blind " + id_text + " 0.5)");
  ASSERT_EQ(t3.size(), 2u);
  EXPECT_NE(t3[1].find("succeeded"), std::string::npos) << t3[1];
  EXPECT_EQ(session->kb().slot(id_text, "color")->str(), "red");
  test::expect_golden("goto_object_sim.trace", rounded(session->agenda().trace().str()));
}

TEST_F(GotoObjectSim, ARefusedActivationFailsTheStepWithTheReason) {
  // follow-object and move-to-object-blind both configure motion control: the second is a conflict.
  const int id = session->agenda().add(read_one("(both-drive)"));
  session->run(30);
  EXPECT_EQ(session->agenda().state(id), TaskState::failed);
  // The skill server's message (the second behaviour's motion goal edge clashes with the first's).
  EXPECT_NE(session->agenda().reason(id).find("skill move-to-object-blind not activated: transaction failed: "),
            std::string::npos)
      << session->agenda().reason(id);
}

}  // namespace
}  // namespace fovea::seq
