// flow.gate: passes the same packet while open, nothing while closed, switched live.

#include "operator_test_support.hpp"

namespace fovea::testing {
namespace {

TEST(Gate, DeclaresAnyInAndOut) {
  const NodeSpec* spec = builtin_registry().find("flow.gate");
  ASSERT_NE(spec, nullptr);
  EXPECT_EQ(spec->input("in")->type, "any");
  EXPECT_FALSE(spec->input("in")->optional);
  EXPECT_EQ(spec->output("out")->type, "any");
  EXPECT_TRUE(spec->param("open")->dynamic);
}

TEST(Gate, OpenForwardsTheSamePacket) {
  NodeHarness h(builtin_registry(), "flow.gate");
  const Origin producer{"seg", "masks"};
  cv::Mat mask(3, 3, CV_8UC1, cv::Scalar(255));
  Packet p = Packet::make<Masks>(std::make_shared<WaveMeta>(), Masks{{"red", mask}}, &producer);
  h.push_packet("in", p);
  ASSERT_TRUE(h.step()) << h.error();
  const Packet& out = h.output("out");
  ASSERT_TRUE(out);
  EXPECT_EQ(out.data(), p.data());  // shared, not copied
  EXPECT_EQ(out.origin(), &producer);
  EXPECT_EQ(out.type().name, "mask");
  EXPECT_EQ(out.as<Masks>()[0].name, "red");
}

TEST(Gate, ClosedBlocksAndReopensLive) {
  NodeHarness h(builtin_registry(), "flow.gate", {{"open", false}});
  h.push("in", Text{"a"});
  ASSERT_TRUE(h.step());
  EXPECT_FALSE(h.output("out"));

  h.set_param("open", true);
  h.push("in", Text{"b"});
  ASSERT_TRUE(h.step());
  ASSERT_NE(h.out<Text>("out"), nullptr);
  EXPECT_EQ(h.out<Text>("out")->text, "b");

  h.set_param("open", false);
  h.push("in", Text{"c"});
  ASSERT_TRUE(h.step());
  EXPECT_FALSE(h.output("out"));
  EXPECT_TRUE(h.all_events().empty());
}

TEST(Gate, EmptyInputGivesEmptyOutput) {
  NodeHarness h(builtin_registry(), "flow.gate");
  ASSERT_TRUE(h.step());
  EXPECT_FALSE(h.output("out"));
}

}  // namespace
}  // namespace fovea::testing
