// sequencer/kb: frames with single inheritance, tell/ask with variables, retraction,
// subscriptions, snapshots, and the vision object database's kb.assert / kb.retract.

#include "sequencer/kb.hpp"

#include <gtest/gtest.h>

#include "sequencer/kb_objects.hpp"

namespace fovea::seq {
namespace {

SExpr q(const char* text) { return read_one(text); }

std::vector<std::string> values(const std::vector<Bindings>& answers, const char* var) {
  std::vector<std::string> out;
  for (const Bindings& b : answers) out.push_back(b.at(var).str());
  return out;
}

class Kb : public ::testing::Test {
 protected:
  void SetUp() override {
    kb.define_frame("object");
    kb.define_frame("ball", "object");
    kb.set_slot("ball", "shape", symbol("round"));
    kb.set_slot("ball", "color", symbol("red"));
    kb.define_frame("b1", "ball");
    kb.define_frame("b2", "ball");
    kb.set_slot("b2", "color", symbol("blue"));  // overrides the class's red
  }
  KnowledgeBase kb;
};

TEST_F(Kb, SlotsAreInheritedAndOverridable) {
  EXPECT_EQ(kb.slot("b1", "shape")->str(), "round");
  EXPECT_EQ(kb.slot("b1", "color")->str(), "red");
  EXPECT_EQ(kb.slot("b2", "color")->str(), "blue");
  EXPECT_FALSE(kb.slot("b1", "weight"));
  EXPECT_TRUE(kb.isa("b1", "object"));
  EXPECT_FALSE(kb.isa("ball", "b1"));
  // Changing the class changes what every non-overriding instance sees.
  kb.set_slot("ball", "color", symbol("green"));
  EXPECT_EQ(kb.slot("b1", "color")->str(), "green");
  EXPECT_EQ(kb.slot("b2", "color")->str(), "blue");
  kb.remove_slot("b2", "color");
  EXPECT_EQ(kb.slot("b2", "color")->str(), "green");
}

TEST_F(Kb, InheritanceRefusesCyclesAndUnknownParents) {
  EXPECT_THROW(kb.define_frame("object", "b1"), KbError);
  EXPECT_THROW(kb.define_frame("x", "nowhere"), KbError);
  EXPECT_THROW(kb.set_slot("nowhere", "color", symbol("red")), KbError);
}

TEST_F(Kb, AskBindsVariablesOverFactsAndFrames) {
  kb.tell(q("(on box-a box-b)"));
  kb.tell(q("(on box-b box-c)"));
  EXPECT_EQ(values(kb.ask(q("(on ?x box-b)")), "?x"), std::vector<std::string>{"box-a"});
  EXPECT_EQ(values(kb.ask(q("(on ?x ?y)")), "?y"), (std::vector<std::string>{"box-b", "box-c"}));
  EXPECT_EQ(values(kb.ask(q("(isa ?o ball)")), "?o"), (std::vector<std::string>{"b1", "b2"}));
  EXPECT_EQ(values(kb.ask(q("(color ?o blue)")), "?o"), std::vector<std::string>{"b2"});
  // A conjunction carries bindings from one pattern to the next; (not P) is negation as failure.
  auto red_balls = kb.ask_all({q("(isa ?o ball)"), q("(color ?o red)")});
  EXPECT_EQ(values(red_balls, "?o"), std::vector<std::string>{"b1"});
  auto tops = kb.ask_all({q("(on ?x ?y)"), q("(not (on ?z ?x))")});
  EXPECT_EQ(values(tops, "?x"), std::vector<std::string>{"box-a"});
  // The same variable twice must match the same value.
  kb.tell(q("(same c c)"));
  kb.tell(q("(same c d)"));
  EXPECT_EQ(kb.ask(q("(same ?v ?v)")).size(), 1u);
  EXPECT_THROW(kb.tell(q("(on ?x box-a)")), KbError);
  EXPECT_EQ(values(kb.ask_all({q("(on ?x ?y)"), q("(= ?y box-c)")}), "?x"), std::vector<std::string>{"box-b"});
  EXPECT_EQ(values(kb.ask_all({q("(on ?x ?y)"), q("(!= ?y box-c)")}), "?x"), std::vector<std::string>{"box-a"});
}

TEST_F(Kb, RetractRemovesEveryMatchAndOnlyThose) {
  kb.tell(q("(on box-a box-b)"));
  kb.tell(q("(on box-b box-c)"));
  kb.tell(q("(clear box-a)"));
  EXPECT_FALSE(kb.tell(q("(clear box-a)")));  // already known
  EXPECT_EQ(kb.retract(q("(on ?x ?y)")), 2u);
  EXPECT_TRUE(kb.ask(q("(on ?x ?y)")).empty());
  EXPECT_EQ(kb.ask(q("(clear ?x)")).size(), 1u);
  EXPECT_EQ(kb.retract(q("(on ?x ?y)")), 0u);
}

TEST_F(Kb, SubscribersSeeTellsRetractsAndInheritedChanges) {
  std::vector<std::string> seen;
  const int id = kb.subscribe(q("(color ?o ?c)"), [&](const KbChange& c) {
    seen.push_back(std::string(c.kind == KbChange::Kind::told ? "+" : "-") + c.fact.str());
  });
  kb.tell(q("(on a b)"));              // not matching: not seen
  kb.set_slot("ball", "color", symbol("green"));  // b1 inherits it, b2 overrides it
  kb.tell(q("(color c7 white)"));
  kb.retract(q("(color c7 ?c)"));
  EXPECT_EQ(seen, (std::vector<std::string>{"-(color b1 red)", "-(color ball red)", "+(color b1 green)",
                                            "+(color ball green)", "+(color c7 white)", "-(color c7 white)"}));
  kb.unsubscribe(id);
  kb.tell(q("(color c8 white)"));
  EXPECT_EQ(seen.size(), 6u);
}

TEST_F(Kb, SnapshotIsSortedAndStaysAsTaken) {
  kb.tell(q("(on box-a box-b)"));
  const KbSnapshot s = kb.snapshot();
  kb.tell(q("(clear box-a)"));
  EXPECT_LT(s.revision, kb.revision());
  EXPECT_EQ(s.str(),
            "(color b1 red)\n(color b2 blue)\n(color ball red)\n(isa b1 ball)\n(isa b1 object)\n(isa b2 ball)\n"
            "(isa b2 object)\n(isa ball object)\n(on box-a box-b)\n(shape b1 round)\n(shape b2 round)\n(shape ball round)\n");
  EXPECT_EQ(kb.snapshot().facts.size(), s.facts.size() + 1);
}

TEST(KbObjects, VisionAssertionsBecomeFramesWithSymbolicSlots) {
  KnowledgeBase kb;
  const json found = {{"id", "o7"}, {"type", "cylinder"}, {"color", "blue"}, {"pos3d", {1.0, 0.5, 0.2}}, {"size", 0.01}};
  EXPECT_EQ(apply_object_event(kb, "kb.assert", found), "");
  EXPECT_TRUE(kb.isa("o7", "cylinder"));
  EXPECT_TRUE(kb.isa("o7", "object"));
  EXPECT_EQ(kb.slot("o7", "color")->str(), "blue");
  EXPECT_FALSE(kb.slot("o7", "pos3d"));  // geometry stays in the vision nodes
  EXPECT_FALSE(kb.slot("o7", "size"));
  // A later assert without a colour removes the old one; a retract removes the frame.
  EXPECT_EQ(apply_object_event(kb, "kb.assert", {{"id", "o7"}, {"type", "cylinder"}}), "");
  EXPECT_FALSE(kb.slot("o7", "color"));
  EXPECT_EQ(apply_object_event(kb, "kb.retract", {{"id", "o7"}}), "");
  EXPECT_FALSE(kb.has_frame("o7"));
  EXPECT_TRUE(kb.has_frame("cylinder"));
}

TEST(KbObjects, MalformedPayloadsSayWhichField) {
  KnowledgeBase kb;
  EXPECT_EQ(apply_object_event(kb, "kb.assert", {{"type", "ball"}}), "kb.assert: payload /id must be a non-empty string or an integer");
  EXPECT_EQ(apply_object_event(kb, "kb.assert", {{"id", 3}}), "kb.assert: payload /type must be a non-empty string");
  EXPECT_EQ(apply_object_event(kb, "object.found", {{"id", 3}}), "event 'object.found' is not kb.assert or kb.retract");
  EXPECT_EQ(apply_object_event(kb, "kb.assert", {{"id", 3}, {"type", "ball"}}), "");
  EXPECT_TRUE(kb.isa("3", "ball"));
}

}  // namespace
}  // namespace fovea::seq
