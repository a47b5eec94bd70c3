// flow.report: one event with the identifiers of a list, once or on change; elements without
// the identifier field and lists below min_count are ignored.
#include "operator_test_support.hpp"

namespace fovea::testing {
namespace {

json ids_of(const NodeHarness& h) {
  for (const auto& e : h.events())
    if (e.name == "search.found") return e.payload["ids"];
  return json();
}

TEST(Report, FiresOnceWithTheIdentifiers) {
  NodeHarness h(builtin_registry(), "flow.report", {{"event", "search.found"}});
  h.push("in", JsonValue{json::array({{{"type", "ball"}}})});  // no id yet: nothing
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_TRUE(h.events().empty());
  h.push("in", JsonValue{json::array({{{"id", "obj-2"}, {"type", "ball"}}, {{"id", "obj-1"}}})});
  ASSERT_TRUE(h.step());
  EXPECT_EQ(ids_of(h), json::array({"obj-1", "obj-2"}));
  h.push("in", JsonValue{json::array({{{"id", "obj-3"}}})});
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.events().empty());  // once
}

TEST(Report, WithoutOnceFiresWhenTheSetChanges) {
  NodeHarness h(builtin_registry(), "flow.report", {{"event", "search.found"}, {"once", false}, {"min_count", 2}});
  auto push = [&](json list) {
    h.push("in", JsonValue{std::move(list)});
    EXPECT_TRUE(h.step()) << h.error();
    return ids_of(h);
  };
  EXPECT_EQ(push(json::array({{{"id", 7}}})), json());  // below min_count
  EXPECT_EQ(push(json::array({{{"id", 7}}, {{"id", 8}}})), json::array({"7", "8"}));
  EXPECT_EQ(push(json::array({{{"id", 8}}, {{"id", 7}}})), json());  // same set
  EXPECT_EQ(push(json::array({{{"id", 8}}, {{"id", 9}}})), json::array({"8", "9"}));
}

TEST(Report, MaxCountZeroReportsTheFirstEmptyList) {  // the reset skill's end
  NodeHarness h(builtin_registry(), "flow.report", {{"event", "database.empty"}, {"min_count", 0}, {"max_count", 0}});
  h.push("in", JsonValue{json::array({{{"id", "obj-1"}}})});
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_TRUE(h.events().empty());
  h.push("in", JsonValue{json::array()});
  ASSERT_TRUE(h.step());
  ASSERT_EQ(h.events().size(), 1u);
  EXPECT_EQ(h.events()[0].name, "database.empty");
  EXPECT_EQ(h.events()[0].payload["ids"], json::array());
  h.push("in", JsonValue{json::array()});
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.events().empty());  // once
}

TEST(Report, MaxCountBelowMinCountIsAConfigError) {  // it could never fire
  auto make = [] {
    NodeHarness h(builtin_registry(), "flow.report", {{"event", "x"}, {"min_count", 2}, {"max_count", 1}});
  };
  EXPECT_THROW(make(), ConfigError);
}

TEST(Report, NonListInputIsIgnored) {
  NodeHarness h(builtin_registry(), "flow.report", {{"event", "x"}});
  h.push("in", JsonValue{json{{"id", "a"}}});
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.events().empty());
}

}  // namespace
}  // namespace fovea::testing
