// sequencer/skill_catalog: the repository's skill declarations load, and a bad declaration gets
// an error naming the file and the JSON pointer.

#include "sequencer/skill_catalog.hpp"

#include <gtest/gtest.h>

#include "sequencer_test_support.hpp"

namespace fovea::seq {
namespace {

TEST(SkillCatalog, RepositoryDeclaresThePapersPrimitives) {
  const SkillCatalog& c = test::repository_skills();
  for (const char* name : {"search-object", "fullsearch", "track", "follow-object", "reset", "move-to-object-blind",
                           "startup-person", "follow-person", "say", "pick-up", "put-down", "stack", "unstack"})
    EXPECT_NE(c.find(name), nullptr) << name;
  const SkillDecl* search = c.find("search-object");
  ASSERT_TRUE(search && search->result);
  EXPECT_EQ(search->arguments, (std::vector<std::string>{"type", "color"}));
  EXPECT_EQ(search->result->event, "search.finished");
  EXPECT_TRUE(search->result->first);
  EXPECT_EQ(search->command->str(), "(search ((type ?type) (color ?color)))");
  EXPECT_EQ(search->behaviour, "graphs/behaviours/vision/search.json");
  const SkillDecl* follow = c.find("follow-object");
  EXPECT_EQ(follow->event("object.reached")->ends, SkillEvent::Ends::success);
  EXPECT_EQ(follow->event("object.lost")->ends, SkillEvent::Ends::failure);
  const SkillDecl* person = c.find("follow-person");
  EXPECT_EQ(person->event("person.lost")->ends, SkillEvent::Ends::none);  // informational: the skill re-acquires
  EXPECT_FALSE(c.find("unstack")->stand_in.empty());
  EXPECT_TRUE(c.find("follow-object")->stand_in.empty());
  EXPECT_FALSE(c.find("say")->at_once);  // it ends when the base's hw.speech has said it
  EXPECT_EQ(c.find("say")->event("speech.said")->ends, SkillEvent::Ends::success);
}

std::vector<std::string> errors_of(const std::string& text) {
  Diagnostics errors;
  EXPECT_FALSE(SkillCatalog::parse(text, "skills/vision/x.json", errors));
  std::vector<std::string> out;
  for (const Diagnostic& d : errors) out.push_back(format(d));
  return out;
}

TEST(SkillCatalog, ErrorsNameFileAndPointer) {
  const std::string base = R"("format": 1, "name": "grab", "server": "vision", "doc": "d", "arguments": ["x"])";
  auto e = errors_of("{" + base + R"j(, "events": [{"name": "grab.done", "ends": "sucess"}]})j");
  ASSERT_EQ(e.size(), 2u);  // the misspelt ending, and so no success event
  EXPECT_NE(e[1].find("at least one event with \"ends\": \"success\""), std::string::npos) << e[1];
  EXPECT_NE(e[0].find("skills/vision/x.json"), std::string::npos) << e[0];
  EXPECT_NE(e[0].find("/events/0/ends"), std::string::npos) << e[0];
  EXPECT_NE(e[0].find("\"sucess\""), std::string::npos) << e[0];

  e = errors_of("{" + base + R"j(, "events": [{"name": "grab.done", "ends": "success"}], "colour": 1})j");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("/colour: unknown key"), std::string::npos) << e[0];

  e = errors_of("{" + base + R"j(, "command": "(grab ?y)", "events": [{"name": "grab.done", "ends": "success"}]})j");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("/command: uses ?y, which is not one of the arguments"), std::string::npos) << e[0];

  e = errors_of(
      "{" + base +
      R"j(, "events": [{"name": "grab.done", "ends": "success"}], "result": {"event": "grab.done", "field": "ids"}})j");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("/result/field"), std::string::npos) << e[0];

  e = errors_of("{" + base + R"j(, "events": [{"name": "grab.note"}]})j");
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NE(e[0].find("/events: an on-event skill needs at least one event with \"ends\": \"success\""),
            std::string::npos)
      << e[0];

  e = errors_of(R"j({"format": 1, "name": "grab", "name": "x"})j");
  ASSERT_FALSE(e.empty());
  EXPECT_NE(e[0].find("duplicate"), std::string::npos) << e[0];
}

}  // namespace
}  // namespace fovea::seq
