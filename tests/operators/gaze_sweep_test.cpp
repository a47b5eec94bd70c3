// gaze.sweep: visits the grid row by row in alternating direction, waits for the PTU to arrive
// and dwells by the wave clock, collects ids only while standing, reports once at the end.
#include "operator_test_support.hpp"

namespace fovea::testing {
namespace {

PtuState at(double pan, double tilt, bool moving = false) {
  PtuState s;
  s.pan = pan;
  s.tilt = tilt;
  s.moving = moving;
  return s;
}

const PtuCmd& step(NodeHarness& h, const PtuState& s, double t) {
  h.clock().set(t);
  h.push("state", s);
  EXPECT_TRUE(h.step()) << h.error();
  return *h.out<PtuCmd>("cmd");
}

TEST(GazeSweep, VisitsTheGridInASnakeAndDwellsAfterArrival) {
  NodeHarness h(builtin_registry(), "gaze.sweep",
                {{"pan", {-0.5, 0.5}}, {"tilt", {-0.4, -0.2}}, {"dwell", 1.0}});
  EXPECT_DOUBLE_EQ(step(h, at(0, 0), 0).pan, -0.5);           // first target
  EXPECT_DOUBLE_EQ(step(h, at(-0.5, -0.4, true), 0.5).pan, -0.5);  // still moving: not arrived
  EXPECT_EQ(count_events(h.all_events(), "sweep.position"), 0);
  step(h, at(-0.5, -0.4), 1.0);  // arrived: dwell starts
  EXPECT_EQ(count_events(h.all_events(), "sweep.position"), 1);
  EXPECT_DOUBLE_EQ(step(h, at(-0.5, -0.4), 1.9).pan, -0.5);   // dwelling
  const PtuCmd& next = step(h, at(-0.5, -0.4), 2.0);          // dwell over: next position
  EXPECT_DOUBLE_EQ(next.pan, 0.5);
  EXPECT_DOUBLE_EQ(next.tilt, -0.4);
  step(h, at(0.5, -0.4), 2.5);
  const PtuCmd& row2 = step(h, at(0.5, -0.4), 3.5);  // second row starts at the same end
  EXPECT_DOUBLE_EQ(row2.pan, 0.5);
  EXPECT_DOUBLE_EQ(row2.tilt, -0.2);
  EXPECT_EQ(row2.mode, PtuCmd::Mode::absolute);
}

TEST(GazeSweep, ReportsEveryIdSeenWhileStandingOnceAtTheEnd) {
  NodeHarness h(builtin_registry(), "gaze.sweep", {{"pan", {0.0, 1.0}}, {"tilt", {-0.3}}, {"dwell", 0.5}});
  h.push("seen", JsonValue{json::array({{{"id", "obj-1"}}})});
  step(h, at(0.3, -0.3, true), 0);  // on the way: obj-1 is not collected
  h.push("seen", JsonValue{json::array({{{"id", "obj-2"}}, {{"type", "ball"}}})});
  step(h, at(0, -0.3), 1);
  step(h, at(0, -0.3), 1.5);  // → second position
  h.push("seen", JsonValue{json::array({{{"id", "obj-3"}}, {{"id", "obj-2"}}})});
  step(h, at(1, -0.3), 2);
  step(h, at(1, -0.3), 2.5);
  step(h, at(1, -0.3), 3.0);
  ASSERT_EQ(count_events(h.all_events(), "sweep.finished"), 1);
  for (const auto& e : h.all_events())
    if (e.name == "sweep.finished") {
      EXPECT_EQ(e.payload["ids"], json::array({"obj-2", "obj-3"}));
      EXPECT_EQ(e.payload["positions"], 2);
    }
  EXPECT_DOUBLE_EQ(h.out<PtuCmd>("cmd")->pan, 1.0);  // keeps holding the last position
}

TEST(GazeSweep, WithEntriesReportsOnlyIdsTheDatabaseStillHolds) {  // fullsearch: obj-1 was replaced
  NodeHarness h(builtin_registry(), "gaze.sweep", {{"pan", {0.0}}, {"tilt", {-0.3}}, {"dwell", 0.5}});
  h.push("seen", JsonValue{json::array({{{"id", "obj-1"}}, {{"id", "obj-2"}}})});
  step(h, at(0, -0.3), 0);
  h.push("seen", JsonValue{json::array({{{"id", "obj-3"}}, {{"id", "obj-2"}}})});
  h.push("entries", JsonValue{json::array({{{"id", "obj-2"}}, {{"id", "obj-3"}}, {{"id", "obj-4"}}})});
  step(h, at(0, -0.3), 0.5);
  ASSERT_EQ(count_events(h.all_events(), "sweep.finished"), 1);
  for (const auto& e : h.all_events())
    if (e.name == "sweep.finished") {
      EXPECT_EQ(e.payload["ids"], json::array({"obj-2", "obj-3"}));
    }
}

TEST(GazeSweep, BadGridsAreConfigurationErrors) {
  EXPECT_THROW(NodeHarness(builtin_registry(), "gaze.sweep", {{"pan", json::array()}}), std::exception);
  EXPECT_THROW(NodeHarness(builtin_registry(), "gaze.sweep", {{"tilt", {"up"}}}), std::exception);
}

}  // namespace
}  // namespace fovea::testing
