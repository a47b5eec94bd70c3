// The skill glue's pure parts (sequencer/skill_bridge.hpp): declarations as skill-server
// bindings, command arguments as behaviour placeholder values, and the agenda's handling of
// `skill.failed` (an activation the skill server refused). The bridge with a running engine is
// goto_object_sim_test.cpp.

#include <gtest/gtest.h>

#include "sequencer/skill_bridge.hpp"
#include "sequencer_test_support.hpp"

namespace fovea::seq {
namespace {

using Then = skills::EventRule::Then;

TEST(SkillBridge, BindingFollowsTheDeclaration) {
  const SkillDecl* search = test::repository_skills().find("search-object");
  ASSERT_TRUE(search);
  const skills::SkillBinding b = binding_of(*search, "/repo");
  EXPECT_EQ(b.name, "search-object");
  EXPECT_EQ(b.behaviour, "/repo/graphs/behaviours/vision/search.json");
  EXPECT_EQ(b.args, (std::vector<std::string>{"type", "color"}));
  ASSERT_EQ(b.events.size(), 2u);
  EXPECT_EQ(b.events[0].on, "search.found");  // the node event it comes from
  EXPECT_EQ(b.events[0].emit, "search.finished");
  EXPECT_EQ(b.events[0].then, Then::succeed);
  EXPECT_EQ(b.events[1].on, "sweep.finished");
  EXPECT_EQ(b.events[1].then, Then::fail);
  const skills::SkillBinding f = binding_of(*test::repository_skills().find("follow-object"), "/repo");
  EXPECT_EQ(f.events[0].on, "object.reached");  // no `from`: the same name
  EXPECT_EQ(f.events[0].emit, "object.reached");
}

TEST(SkillBridge, ArgumentsBecomePlaceholderValues) {
  EXPECT_EQ(skill_argument(read_one("ball")), json("ball"));
  EXPECT_EQ(skill_argument(read_one("0.4")), json(0.4));
  EXPECT_EQ(skill_argument(read_one("((type ball) (color red))")), json({{"type", "ball"}, {"color", "red"}}));
  EXPECT_EQ(skill_argument(read_one("(b1 b2)")), json::array({"b1", "b2"}));
  EXPECT_EQ(skill_argument(read_one("(((type ball)) ((type cup)))")),
            json::array({json{{"type", "ball"}}, json{{"type", "cup"}}}));
}

TEST(SkillBridge, SkillFailedFailsTheCallingStepWithTheReason) {
  TaskNetLibrary lib;
  lib.load_text("(define-rap (look) (method (task-net (try-in-order (follow-object b1) (search-object ball red)))))",
                "look.rap", test::repository_skills());
  KnowledgeBase kb;
  Agenda agenda(lib, test::repository_skills(), kb);
  const int id = agenda.add(read_one("(look)"));
  agenda.step(0);
  // For another call: ignored.
  agenda.step(0.1, {{kSkillFailed, {{"reason", "other"}}, "follow-object", 7}});
  EXPECT_EQ(agenda.state(id), TaskState::running);
  const auto cs = agenda.step(0.2, {{kSkillFailed, {{"reason", "node 'motion' is configured by move-to-object-blind"}},
                                     "follow-object", 1}});
  EXPECT_EQ(test::commands_text(cs), "deactivate call=1 follow-object\nactivate call=2 (search-object ball red)\n");
  EXPECT_EQ(agenda.trace().lines_containing("failed    #3")[0],
            "   0.200 failed    #3     (follow-object b1) -- skill follow-object not activated: node 'motion' is "
            "configured by move-to-object-blind");
  agenda.step(0.3, {{kSkillFailed, {{"reason", "no behaviour"}}, "", 2}});
  EXPECT_EQ(agenda.state(id), TaskState::failed);
  EXPECT_NE(agenda.reason(id).find("skill search-object not activated: no behaviour"), std::string::npos) << agenda.reason(id);
}

}  // namespace
}  // namespace fovea::seq
