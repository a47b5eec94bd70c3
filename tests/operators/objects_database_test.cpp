// objects.database: the paper's figure 7 as an exact event sequence, misses while in view, the
// field of view from the robot description, regions per type, requests, reset and the C++ API.

#include <numbers>

#include "object_test_support.hpp"
#include "operators/objects/database.hpp"
#include "robot/camera_geometry.hpp"

namespace fovea::testing {
namespace {

NodeHarness database(json params = json::object()) {
  return NodeHarness(builtin_registry(), "objects.database", std::move(params));
}

// One frame of observations seen from `pose`; returns the ids the database gave, in input order.
std::vector<std::string> observe(NodeHarness& h, Objects objects, const Pose& pose) {
  h.push_packet("objects", posed_packet(std::move(objects), pose));
  EXPECT_TRUE(h.step()) << h.error();
  std::vector<std::string> ids;
  for (const auto& o : *h.out<Objects>("objects")) ids.push_back(o.id.value_or("-"));
  return ids;
}

// The events of the last step as "name id type/color[ reason]".
std::vector<std::string> changes(const NodeHarness& h) {
  std::vector<std::string> out;
  for (const auto& e : h.events()) {
    if (e.name != "kb.assert" && e.name != "kb.retract") continue;
    out.push_back(e.name + " " + e.payload["id"].get<std::string>() + " " + e.payload["type"].get<std::string>() +
                  "/" + e.payload["color"].get<std::string>() + " " + e.payload["reason"].get<std::string>());
  }
  return out;
}

const json* entry(const NodeHarness& h, const std::string& id) {
  for (const auto& e : h.out<JsonValue>("entries")->value)
    if (e["id"] == id) return &e;
  return nullptr;
}

using Lines = std::vector<std::string>;

// Figure 7: A red ball, B blue ball, D out of view; then a red ball near A, a yellow ball near B
// and a green ball at C (where nothing was).
TEST(ObjectsDatabase, Figure7) {
  NodeHarness h = database({{"fov", 1.2}, {"fov_range", 6}, {"radius", 0.4}});
  const Pose ahead = base_pose(0, 0, 0);
  EXPECT_EQ(observe(h, {placed("ball", "red", 2, 0.5), placed("ball", "blue", 3, -0.5),
                        placed("ball", "red", -2, 0.3)}, ahead),
            (Lines{"obj-1", "obj-2", "obj-3"}));
  EXPECT_EQ(changes(h), (Lines{"kb.assert obj-1 ball/red observed", "kb.assert obj-2 ball/blue observed",
                               "kb.assert obj-3 ball/red observed"}));

  EXPECT_EQ(observe(h, {placed("ball", "red", 2.1, 0.55), placed("ball", "yellow", 3.05, -0.5),
                        placed("ball", "green", 2.5, 1.2)}, ahead),
            (Lines{"obj-1", "obj-4", "obj-5"}));
  EXPECT_EQ(changes(h), (Lines{"kb.retract obj-2 ball/blue replaced", "kb.assert obj-4 ball/yellow observed",
                               "kb.assert obj-5 ball/green observed"}));
  ASSERT_NE(entry(h, "obj-1"), nullptr);
  EXPECT_EQ((*entry(h, "obj-1"))["pos3d"], json({2.1, 0.55, 0.0})) << "A keeps its id and moves";
  EXPECT_EQ(entry(h, "obj-2"), nullptr);
  ASSERT_NE(entry(h, "obj-3"), nullptr) << "D, behind the robot, is left alone";
  EXPECT_EQ((*entry(h, "obj-3"))["misses"], 0);
  EXPECT_EQ((*entry(h, "obj-3"))["pos3d"], json({-2.0, 0.3, 0.0}));
  EXPECT_EQ(h.out<JsonValue>("entries")->value.size(), 4u);
}

TEST(ObjectsDatabase, AnEntryInViewButUnseenIsRetractedOnlyAfterMissFrames) {
  NodeHarness h = database({{"fov", 1.2}, {"miss_frames", 3}});
  const Pose ahead = base_pose(0, 0, 0);
  observe(h, {placed("ball", "red", 2, 0), placed("ball", "blue", -2, 0)}, ahead);
  for (int frame = 1; frame <= 2; ++frame) {
    observe(h, {}, ahead);
    EXPECT_TRUE(h.events().empty()) << "frame " << frame;
    EXPECT_EQ((*entry(h, "obj-1"))["misses"], frame);
  }
  observe(h, {placed("ball", "red", 2, 0)}, ahead);  // seen again: the count starts over
  EXPECT_EQ((*entry(h, "obj-1"))["misses"], 0);
  for (int frame = 1; frame <= 2; ++frame) observe(h, {}, ahead);
  observe(h, {}, ahead);
  EXPECT_EQ(changes(h), Lines{"kb.retract obj-1 ball/red missed"});
  EXPECT_NE(entry(h, "obj-2"), nullptr);
  // Turning round brings the blue ball into view: it is missed from then on.
  const Pose back = base_pose(0, 0, std::numbers::pi);
  for (int frame = 1; frame <= 3; ++frame) observe(h, {}, back);
  EXPECT_EQ(changes(h), Lines{"kb.retract obj-2 ball/blue missed"});
}

TEST(ObjectsDatabase, TheRobotDescriptionDecidesWhatIsInView) {
  NodeHarness h = database({{"robot", FOVEA_SOURCE_DIR "/graphs/robots/b21.json"}, {"miss_frames", 1}});
  RobotDescription robot;
  ASSERT_TRUE(load_robot_description(FOVEA_SOURCE_DIR "/graphs/robots/b21.json", robot).empty());
  const Pose pose = base_pose(0, 0, 0, 0, -0.5);
  const Eigen::Vector3d centre = *floor_point(*camera_view(robot, pose), 319.5, 239.5);
  observe(h, {placed("ball", "red", centre.x(), centre.y()), placed("ball", "red", centre.x(), 3)}, pose);
  observe(h, {}, pose);
  EXPECT_EQ(changes(h), Lines{"kb.retract obj-1 ball/red missed"}) << "obj-2 lies outside the image";
  EXPECT_NE(entry(h, "obj-2"), nullptr);
}

TEST(ObjectsDatabase, TheRegionRadiusComesFromTheModelBase) {
  ScratchDir dir;
  auto models = write_file(dir / "objects.json", test_model_base().dump());
  NodeHarness h = database({{"models", models.string()}, {"radius", 2.0}});
  const Pose ahead = base_pose(0, 0, 0);
  observe(h, {placed("ball", "red", 2, 0), placed("trashcan", "blue", 2, 3)}, ahead);
  // 0.5 m is outside a ball's region (0.4) but inside a trashcan's (0.6).
  EXPECT_EQ(observe(h, {placed("ball", "red", 2.5, 0), placed("trashcan", "blue", 2.5, 3)}, ahead),
            (Lines{"obj-3", "obj-2"}));
  EXPECT_EQ(changes(h), Lines{"kb.assert obj-3 ball/red observed"});
  // A balloon has no radius of its own there: the `radius` parameter.
  observe(h, {placed("balloon", "red", 6, 0)}, ahead);
  EXPECT_EQ(observe(h, {placed("balloon", "red", 7.5, 0)}, ahead), Lines{"obj-4"});
}

TEST(ObjectsDatabase, ObjectsWithoutAPositionGetNoIdentifier) {
  NodeHarness h = database();
  Object unplaced{make_blob("red", 500), "ball"};
  EXPECT_EQ(observe(h, {unplaced}, base_pose(0, 0, 0)), Lines{"-"});
  EXPECT_TRUE(h.events().empty());
}

TEST(ObjectsDatabase, RequestsByIdentifierAndPositionRelativeToTheRobot) {
  NodeHarness h = database();
  observe(h, {placed("ball", "red", 1, 2)}, base_pose(0, 0, 0));
  // The robot has moved to (1, 0) and faces +y: the ball is 2 m straight ahead.
  Objects none;
  observe(h, none, base_pose(1, 0, std::numbers::pi / 2));
  h.push("request", JsonValue{json::object({{"id", "obj-1"}})});
  ASSERT_TRUE(h.step()) << h.error();
  const json& reply = h.out<JsonValue>("reply")->value;
  EXPECT_EQ(reply["type"], "ball");
  EXPECT_EQ(reply["color"], "red");
  EXPECT_EQ(reply["pos3d"], json({1.0, 2.0, 0.0}));
  EXPECT_NEAR(reply["pos2d"][0].get<double>(), 0, 1e-9);
  EXPECT_NEAR(reply["pos2d"][1].get<double>(), 2, 1e-9);
  EXPECT_EQ(reply["refpoint"], json({0.0, 0.0, 0.0})) << "where the robot stood when it saw the ball";
  EXPECT_EQ(reply["features"]["size"], 500);
  EXPECT_EQ(h.out<JsonValue>("entries"), nullptr) << "a request alone changes nothing";

  h.push("request", JsonValue{json::object({{"id", "obj-9"}})});
  ASSERT_TRUE(h.step());
  EXPECT_EQ(h.out<JsonValue>("reply")->value, json({{"id", "obj-9"}, {"error", "unknown id"}}));
  h.push("request", JsonValue{json("obj-1")});
  ASSERT_TRUE(h.step());
  EXPECT_TRUE(h.out<JsonValue>("reply")->value.contains("error"));
}

TEST(ObjectsDatabase, ResetRetractsEverythingAndIdentifiersAreNeverReused) {
  NodeHarness h = database();
  observe(h, {placed("ball", "red", 1, 0), placed("block", "green", 3, 0)}, base_pose(0, 0, 0));
  h.push("reset", JsonValue{json::object()});
  ASSERT_TRUE(h.step());
  EXPECT_EQ(changes(h), (Lines{"kb.retract obj-1 ball/red reset", "kb.retract obj-2 block/green reset"}));
  EXPECT_EQ(count_events(h.events(), "kb.reset"), 1);
  EXPECT_TRUE(h.out<JsonValue>("entries")->value.empty());
  EXPECT_EQ(observe(h, {placed("ball", "red", 1, 0)}, base_pose(0, 0, 0)), Lines{"obj-3"});
}

TEST(ObjectsDatabase, ATickAloneChangesAndSendsNothing) {  // the base behaviour's trigger
  NodeHarness h = database();
  observe(h, {placed("ball", "red", 1, 0)}, base_pose(0, 0, 0));
  h.push("tick", JsonValue{json::object()});
  ASSERT_TRUE(h.step()) << h.error();
  EXPECT_TRUE(h.events().empty());
  EXPECT_EQ(h.out<JsonValue>("entries"), nullptr);
  EXPECT_EQ(h.out<Objects>("objects"), nullptr);
  auto db = dynamic_cast<ops::ObjectsDatabase&>(h.node()).database();
  EXPECT_EQ(db->entries().size(), 1u);
}

TEST(ObjectsDatabase, TheSkillsQueryTheDatabaseInCpp) {
  NodeHarness h = database();
  observe(h, {placed("ball", "red", 1, 0)}, base_pose(0, 0, 0));
  auto db = dynamic_cast<ops::ObjectsDatabase&>(h.node()).database();
  std::optional<DatabaseEntry> e = db->find("obj-1");
  ASSERT_TRUE(e);
  EXPECT_EQ(e->object.type, "ball");
  EXPECT_EQ(e->object.id, "obj-1");
  EXPECT_FALSE(db->find("obj-2"));
  EXPECT_FALSE(db->find("ball"));
  EXPECT_EQ(db->entries().size(), 1u);
}

}  // namespace
}  // namespace fovea::testing
