// objects.select: picks one identifier, found / lost after more than lost_frames misses / found
// again, reached once, goal from pos2d, and a new id starts over.
#include "operator_test_support.hpp"

namespace fovea::testing {
namespace {

Object obj(const std::string& id, double bearing, double range) {
  Object o;
  o.id = id;
  o.type = "ball";
  o.color = "red";
  o.centroid = {100, 200};
  o.pos2d = std::array<double, 2>{bearing, range};
  return o;
}

void frame(NodeHarness& h, Objects objects) {
  h.push("objects", std::move(objects));
  ASSERT_TRUE(h.step()) << h.error();
}

TEST(ObjectSelect, FoundLostFoundAndReachedOnce) {
  NodeHarness h(builtin_registry(), "objects.select", {{"id", "obj-2"}, {"lost_frames", 5}, {"reach", 0.7}});
  frame(h, {obj("obj-1", 0, 1)});  // another object: not ours
  EXPECT_TRUE(h.out<Blobs>("target")->empty());
  EXPECT_TRUE(h.events().empty());  // never seen, so never lost
  frame(h, {obj("obj-1", 0, 1), obj("obj-2", 0.3, 2.0)});
  ASSERT_EQ(h.out<Blobs>("target")->size(), 1u);
  EXPECT_DOUBLE_EQ(h.out<Blobs>("target")->at(0).centroid[0], 100);
  EXPECT_DOUBLE_EQ(h.out<Goal>("goal")->heading, 0.3);
  EXPECT_DOUBLE_EQ(h.out<Goal>("goal")->distance, 2.0);
  EXPECT_EQ(count_events(h.events(), "object.found"), 1);
  for (int i = 0; i < 5; ++i) frame(h, {});
  EXPECT_EQ(count_events(h.all_events(), "object.lost"), 0);  // five misses: not yet
  frame(h, {});
  EXPECT_EQ(count_events(h.events(), "object.lost"), 1);  // the sixth
  frame(h, {});
  EXPECT_EQ(count_events(h.all_events(), "object.lost"), 1);  // once
  frame(h, {obj("obj-2", 0, 0.65)});
  EXPECT_EQ(count_events(h.events(), "object.found"), 1);
  EXPECT_EQ(count_events(h.events(), "object.reached"), 1);
  frame(h, {obj("obj-2", 0, 0.5)});
  EXPECT_EQ(count_events(h.all_events(), "object.reached"), 1);
}

TEST(ObjectSelect, ANewIdStartsOver) {
  NodeHarness h(builtin_registry(), "objects.select", {{"id", "obj-1"}, {"reach", 1.0}});
  frame(h, {obj("obj-1", 0, 0.5)});
  EXPECT_EQ(count_events(h.events(), "object.reached"), 1);
  h.set_param("id", "obj-9");
  frame(h, {obj("obj-9", 0, 0.5)});
  EXPECT_EQ(count_events(h.events(), "object.found"), 1);
  EXPECT_EQ(count_events(h.events(), "object.reached"), 1);
}

}  // namespace
}  // namespace fovea::testing
