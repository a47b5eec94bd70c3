// The node contract pieces: spec builder, registry, parameters, events, clocks, packets.
#include <gtest/gtest.h>

#include <thread>

#include "engine/params.hpp"
#include "engine/registry.hpp"
#include "tests/support/graph_fixture.hpp"
#include "tests/support/harness.hpp"

namespace fovea::testing {
namespace {

TEST(SpecBuilder, PortHandlesMustBeDeclaredInIndexOrder) {
  constexpr In<cv::Mat> first{0}, second{1};
  EXPECT_THROW(SpecBuilder("x.y").input(second, "b", InputMode::trigger, ""), std::logic_error);
  NodeSpec s = SpecBuilder("x.y").input(first, "a", InputMode::trigger, "").input(second, "b", InputMode::latest, "");
  EXPECT_EQ(s.input_index("b"), 1);
  EXPECT_EQ(s.inputs[1].type, "image");
  EXPECT_EQ(s.inputs[1].mode, InputMode::latest);
}

TEST(SpecBuilder, ParametersAreDeclaredOnce) {
  EXPECT_THROW(SpecBuilder("x.y").flag("a", true, "").flag("a", false, ""), std::logic_error);
}

TEST(Registry, RejectsDuplicateTypesAndUnknownPortTypes) {
  Registry r;
  register_test_nodes(r);
  EXPECT_THROW(register_test_nodes(r), std::logic_error);
  NodeSpec bad = SpecBuilder("x.bad");
  bad.inputs.push_back({"in", "no_such_type", InputMode::trigger, "", false, 0, {}});
  EXPECT_THROW(r.add(bad, [] { return std::unique_ptr<Node>(); }), std::logic_error);
  EXPECT_THROW(r.create("x.none"), std::out_of_range);
}

TEST(Registry, JsonListsPortsParametersAndEvents) {
  json j = test_registry().to_json();
  bool found = false;
  for (const auto& t : j["types"]) {
    if (t["type"] != "test.add") continue;
    found = true;
    EXPECT_EQ(t["inputs"].size(), 3u);
    EXPECT_EQ(t["inputs"][2]["mode"], "latest");
    EXPECT_EQ(t["inputs"][1]["optional"], true);
  }
  EXPECT_TRUE(found);
}

TEST(Registry, SchemaNamesEveryTypeAndItsParameters) {
  json s = test_registry().schema();
  auto types = s["$defs"]["node"]["properties"]["type"]["enum"];
  EXPECT_NE(std::find(types.begin(), types.end(), "io.image_folder"), types.end());
  EXPECT_EQ(s["properties"]["fovea"]["const"], 1);
}

TEST(Params, ChecksTypeRangeAndChoices) {
  ParamSpec n{"size", ParamType::integer, 3, 1, 99, {}, "", false};
  EXPECT_EQ(check_param_value(n, 5), "");
  EXPECT_NE(check_param_value(n, 0).find("out of range [1, 99]"), std::string::npos);
  EXPECT_NE(check_param_value(n, 2.5).find("expected an integer"), std::string::npos);
  EXPECT_NE(check_param_value(n, "3").find("expected an integer, got a string"), std::string::npos);
  ParamSpec c{"op", ParamType::string, "open", {}, {}, {"open", "close"}, "", false};
  EXPECT_NE(check_param_value(c, "opne").find("is not one of open, close"), std::string::npos);
  ParamSpec l{"colors", ParamType::string_list, json::array(), {}, {}, {}, "", false};
  EXPECT_EQ(check_param_value(l, json::array({"red"})), "");
  EXPECT_NE(check_param_value(l, json::array({1})).find("array of strings"), std::string::npos);
}

TEST(Params, CompletesDefaultsAndResolvesPaths) {
  const NodeSpec* spec = test_registry().find("io.image_folder");
  Diagnostics errors;
  json p = complete_params(*spec, {{"path", "imgs"}}, "/data/graphs", "g.json", "/nodes/cam/params", errors);
  EXPECT_TRUE(errors.empty());
  EXPECT_EQ(p["path"], "/data/graphs/imgs");
  EXPECT_EQ(p["loop"], false);
  complete_params(*spec, json::object(), "/", "g.json", "/nodes/cam/params", errors);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].message.find("missing required parameter \"path\""), std::string::npos) << errors[0].message;
}

TEST(Events, GlobPatterns) {
  EXPECT_TRUE(glob_match("object.*", "object.found"));
  EXPECT_TRUE(glob_match("*", ""));
  EXPECT_TRUE(glob_match("*.lost", "person.lost"));
  EXPECT_TRUE(glob_match("p*n.l?st", "person.lost"));
  EXPECT_FALSE(glob_match("object.*", "objects.found"));
  EXPECT_FALSE(glob_match("person.lost", "person.lost2"));
}

TEST(Events, SubscribersFilterByNameAndNode) {
  EventBus bus;
  std::vector<std::string> a, b, all;
  bus.subscribe({"object.*"}, {}, [&](const Event& e) { a.push_back(e.name); });
  int id = bus.subscribe({}, {"cam"}, [&](const Event& e) { b.push_back(e.name); });
  bus.subscribe({}, {}, [&](const Event& e) {
    all.push_back(e.name);
    if (all.size() == 1) bus.subscribe({}, {}, [](const Event&) {});  // a handler may subscribe
  });
  bus.publish({"object.found", "seg"});
  bus.publish({"node.error", "cam"});
  bus.unsubscribe(id);
  bus.publish({"node.error", "cam"});
  EXPECT_EQ(a, (std::vector<std::string>{"object.found"}));
  EXPECT_EQ(b, (std::vector<std::string>{"node.error"}));
  EXPECT_EQ(all.size(), 3u);
}

TEST(ManualClock, SleepersWakeWhenTimeReachesThem) {
  ManualClock clock;
  std::atomic<int> woke{0};
  std::thread t([&] {
    if (clock.sleep_until(0.5)) ++woke;
  });
  clock.wait_for_sleepers(1);
  EXPECT_EQ(woke.load(), 0);
  clock.advance(0.25);
  EXPECT_EQ(clock.sleepers(), 1);
  clock.advance(0.25);
  t.join();
  EXPECT_EQ(woke.load(), 1);
  EXPECT_DOUBLE_EQ(clock.now(), 0.5);
  clock.set(0.1);  // never backwards
  EXPECT_DOUBLE_EQ(clock.now(), 0.5);
}

TEST(ManualClock, InterruptWakesSleepersWithFalse) {
  ManualClock clock;
  bool result = true;
  std::thread t([&] { result = clock.sleep_until(100); });
  clock.wait_for_sleepers(1);
  clock.interrupt();
  t.join();
  EXPECT_FALSE(result);
}

TEST(Packet, TypedAccessChecksTheType) {
  auto meta = std::make_shared<WaveMeta>();
  Packet p = Packet::make(meta, Text{"hello"});
  EXPECT_EQ(p.as<Text>().text, "hello");
  EXPECT_EQ(p.type().name, "text");
  EXPECT_EQ(p.value_json(), "hello");
  EXPECT_THROW(p.as<JsonValue>(), std::bad_cast);
  EXPECT_EQ(p.try_as<JsonValue>(), nullptr);
}

TEST(Stats, HistogramQuantiles) {
  DurationHistogram h;
  for (int i = 1; i <= 100; ++i) h.record(i * 1e-6);
  EXPECT_NEAR(h.mean(), 50.5e-6, 1e-7);
  EXPECT_NEAR(h.quantile(0.99), 99e-6, 99e-6 * 0.1);
  EXPECT_EQ(h.count(), 100);
}

TEST(Harness, DrivesANodeAndRecordsItsEvents) {
  NodeHarness h(test_registry(), "test.fail", {{"every", 2}});
  h.push("in", Text{"a"});
  EXPECT_TRUE(h.step());
  ASSERT_TRUE(h.output("out"));
  EXPECT_EQ(h.output("out").as<Text>().text, "a");
  h.push("in", Text{"b"});
  EXPECT_FALSE(h.step());
  EXPECT_EQ(h.error(), "planned failure 1");
  EXPECT_FALSE(h.output("out"));
  EXPECT_THROW(NodeHarness(test_registry(), "test.fail", {{"every", 0}}), std::invalid_argument);
}

}  // namespace
}  // namespace fovea::testing

namespace fovea::testing {
namespace {

TEST(Context, AWronglyTypedPacketIsANamedError) {
  NodeHarness h(test_registry(), "test.add");
  h.push("a", Text{"not json"});  // what an `any` output could deliver past validation
  EXPECT_FALSE(h.step());
  EXPECT_EQ(h.error(), "input a takes json but received a text packet");
}

}  // namespace
}  // namespace fovea::testing
