// classify.objects: tilt-dependent bounds from the frame's pose, restrictive rejection, ambiguity,
// wildcards, a live change of the object list, events, and the floor point of a classified blob.

#include <numbers>

#include "object_test_support.hpp"
#include "robot/camera_geometry.hpp"

namespace fovea::testing {
namespace {

class ClassifyObjectsTest : public ::testing::Test {
 protected:
  NodeHarness classifier(const json& list, json extra = json::object()) {
    json params = {{"models", write_file(dir_ / "objects.json", test_model_base().dump()).string()}, {"objects", list}};
    params.update(extra);
    return NodeHarness(builtin_registry(), "classify.objects", params);
  }
  // Classifies blobs of one frame at `tilt` (from the frame's pose) and returns "type/color" each.
  static std::vector<std::string> classify(NodeHarness& h, Blobs blobs, std::optional<double> tilt) {
    h.push_packet("blobs", posed_packet(std::move(blobs), tilt ? tilt_pose(*tilt) : Pose{}));
    EXPECT_TRUE(h.step()) << h.error();
    std::vector<std::string> out;
    if (const Objects* objects = h.out<Objects>("objects"))
      for (const auto& o : *objects) out.push_back(o.type + "/" + o.color);
    return out;
  }
  ScratchDir dir_;
};

using Names = std::vector<std::string>;

TEST_F(ClassifyObjectsTest, BoundsHalfwayBetweenTwoTiltEntries) {
  NodeHarness h = classifier(json::parse(R"([{"type": "ball", "color": "red"}])"));
  // At tilt -0.4 the ball's size bound is [200, 1500]: halfway between [100, 1000] and [300, 2000].
  EXPECT_EQ(classify(h, {make_blob("red", 1450)}, -0.4), Names{"ball/red"});
  EXPECT_EQ(classify(h, {make_blob("red", 1550)}, -0.4), Names{});
  EXPECT_EQ(classify(h, {make_blob("red", 210)}, -0.4), Names{"ball/red"});
  EXPECT_EQ(classify(h, {make_blob("red", 190)}, -0.4), Names{});
  // The same blobs nearer (tilt -0.6) or farther (-0.2) fall the other way.
  EXPECT_EQ(classify(h, {make_blob("red", 1550)}, -0.2), Names{"ball/red"});
  EXPECT_EQ(classify(h, {make_blob("red", 190)}, -0.6), Names{"ball/red"});
}

TEST_F(ClassifyObjectsTest, FramesWithoutAPoseUseTheDefaultTilt) {
  NodeHarness h = classifier(json::parse(R"([{"type": "ball"}])"), {{"default_tilt", -0.6}});
  EXPECT_EQ(classify(h, {make_blob("red", 1200)}, std::nullopt), Names{});  // max 1000 at -0.6
  h.set_param("default_tilt", -0.2);
  EXPECT_EQ(classify(h, {make_blob("red", 1200)}, std::nullopt), Names{"ball/red"});
  EXPECT_EQ(classify(h, {make_blob("red", 1200)}, -0.6), Names{}) << "the frame's tilt wins over the default";
}

TEST_F(ClassifyObjectsTest, RestrictiveRejection) {
  NodeHarness h = classifier(json::parse(R"([{"type": "ball"}, {"type": "trashcan"}])"));
  // One feature outside is enough; so is a colour the model never has.
  EXPECT_EQ(classify(h, {make_blob("blue", 500, 1.35)}, -0.4), Names{});  // too eccentric for a ball
  EXPECT_EQ(classify(h, {make_blob("orange", 500)}, -0.4), Names{});
  EXPECT_EQ(classify(h,
                     {make_blob("blue", 500), make_blob("blue", 500, 2.0, {0, 0, 20, 40}),
                      make_blob("blue", 500, 2.0, {0, 0, 20, 80})},
                     -0.4),
            (Names{"ball/blue", "trashcan/blue"}))
      << "aspect 4 is no trashcan";
}

TEST_F(ClassifyObjectsTest, ABlobThatFitsTwoModelsIsDroppedUnlessTheListAsksForOne) {
  const Blob red = make_blob("red", 900);  // a ball [200, 1500] and a balloon [800, 4000] at -0.4
  NodeHarness both = classifier(json::parse(R"([{"type": "ball"}, {"type": "trashcan"}])"));
  EXPECT_EQ(classify(both, {red}, -0.4), Names{}) << "ambiguous with the balloon model, though not asked for";
  NodeHarness any = classifier(json::parse(R"([{"type": "notype", "color": "red"}])"));
  EXPECT_EQ(classify(any, {red, make_blob("red", 2500)}, -0.4), Names{"balloon/red"});
  NodeHarness ball = classifier(json::parse(R"([{"type": "ball", "color": "red"}])"));
  EXPECT_EQ(classify(ball, {red}, -0.4), Names{"ball/red"});
}

TEST_F(ClassifyObjectsTest, Wildcards) {
  const Blobs blobs{make_blob("yellow", 500), make_blob("blue", 500), make_blob("yellow", 500, 2.0, {0, 0, 20, 40}),
                    make_blob("green", 500)};
  NodeHarness yellow = classifier(json::parse(R"([{"type": "notype", "color": "yellow"}])"));
  EXPECT_EQ(classify(yellow, blobs, -0.4), (Names{"ball/yellow", "trashcan/yellow"}));
  NodeHarness balls = classifier(json::parse(R"([{"type": "ball", "color": "nocolor"}])"));
  EXPECT_EQ(classify(balls, blobs, -0.4), (Names{"ball/yellow", "ball/blue", "ball/green"}));
  NodeHarness all = classifier(json::parse(R"([{}])"));
  EXPECT_EQ(classify(all, blobs, -0.4), (Names{"ball/yellow", "ball/blue", "trashcan/yellow", "ball/green"}));
  NodeHarness none = classifier(json::array());
  EXPECT_EQ(classify(none, blobs, -0.4), Names{}) << "no active command: nothing is searched";
}

TEST_F(ClassifyObjectsTest, APartIsReadOnlyWhenNothingOfItsBlobIsNamed) {
  // blob.extract's split: parts follow the whole blobs, part_of naming theirs.
  NodeHarness h = classifier(json::parse(R"([{"type": "notype", "color": "nocolor"}])"));
  Blob whole_ball = make_blob("red", 500), no_model = make_blob("blue", 5000, 3.0);
  Blob part_of_ball = make_blob("red", 300), part_of_other = make_blob("blue", 400);
  part_of_ball.part_of = 0;
  part_of_other.part_of = 1;
  EXPECT_EQ(classify(h, {whole_ball, no_model, part_of_ball, part_of_other}, -0.4), (Names{"ball/red", "ball/blue"}))
      << "the ball's part is not a second ball; the blob no model fits is read by its part";
  const Objects* objects = h.out<Objects>("objects");
  ASSERT_TRUE(objects && objects->size() == 2);
  EXPECT_FALSE((*objects)[1].part_of) << "part_of indexes blobs, not objects";
  // A part whose index names no blob of the list is read as a blob of its own.
  part_of_other.part_of = 7;
  EXPECT_EQ(classify(h, {part_of_other}, -0.4), Names{"ball/blue"});
}

TEST_F(ClassifyObjectsTest, APartAndItsRejoinedReadingAreOneObject) {
  // blob.extract puts caps back on a part as one more part (`rejoins` = the part's index): two
  // readings of one piece, of which the first named is the only object.
  NodeHarness h = classifier(json::parse(R"([{"type": "notype", "color": "nocolor"}])"));
  Blob no_model = make_blob("red", 5000, 3.0), with_cap = make_blob("red", 600), piece = make_blob("red", 500),
       other = make_blob("red", 400);
  for (Blob* b : {&with_cap, &piece, &other}) b->part_of = 0;
  with_cap.rejoins = 2;
  EXPECT_EQ(classify(h, {no_model, with_cap, piece, other}, -0.4), (Names{"ball/red", "ball/red"}));
  const Objects* objects = h.out<Objects>("objects");
  ASSERT_TRUE(objects && objects->size() == 2);
  EXPECT_EQ((*objects)[0].size, 600) << "the reading with its cap, not the piece again";
  EXPECT_EQ((*objects)[1].size, 400) << "another part of the blob is another object";
  EXPECT_FALSE((*objects)[0].rejoins) << "rejoins indexes blobs, not objects";
  // A rejoins that names no part of the same blob (here the whole) is no second reading.
  with_cap.rejoins = 0;
  EXPECT_EQ(classify(h, {no_model, with_cap, piece}, -0.4), (Names{"ball/red", "ball/red"}));
  // When the reading with the cap fits no model, the piece is read.
  with_cap.rejoins = 2;
  with_cap.eccentricity = 3.0;
  EXPECT_EQ(classify(h, {no_model, with_cap, piece}, -0.4), (Names{"ball/red"}));
  EXPECT_EQ(h.out<Objects>("objects")->front().size, 500);
}

TEST_F(ClassifyObjectsTest, AWholeThatIsOneTypeWhilePartOfItIsAnotherIsAmbiguous) {
  // The whole blob fits the trashcan only, a part cut from it the ball only: one trashcan, or a
  // ball beside something? Like a blob that fits two models, it is not named, nor are its parts.
  NodeHarness h = classifier(json::parse(R"([{"type": "notype", "color": "nocolor"}])"));
  const Blob whole = make_blob("blue", 3000, 2.0, {100, 100, 40, 80});
  Blob ball_part = make_blob("blue", 500), nothing_part = make_blob("blue", 5000, 3.0),
       trashcan_part = make_blob("blue", 2000, 1.8, {100, 130, 30, 50});
  for (Blob* b : {&ball_part, &nothing_part, &trashcan_part}) b->part_of = 0;
  EXPECT_EQ(classify(h, {whole}, -0.4), Names{"trashcan/blue"});
  EXPECT_EQ(classify(h, {whole, ball_part}, -0.4), Names{});
  EXPECT_EQ(classify(h, {whole, nothing_part, trashcan_part}, -0.4), Names{"trashcan/blue"})
      << "parts that fit nothing, or the whole's own type, leave the whole its reading";
  // A part of an unasked type counts too, and so does an unasked whole: the base as a whole
  // decides what the blob may be.
  NodeHarness trashcans_and_red_balls =
      classifier(json::parse(R"([{"type": "trashcan", "color": "blue"}, {"type": "ball", "color": "red"}])"));
  EXPECT_EQ(classify(trashcans_and_red_balls, {whole, ball_part}, -0.4), Names{});
  NodeHarness balls_and_balloons =
      classifier(json::parse(R"([{"type": "ball", "color": "blue"}, {"type": "balloon", "color": "red"}])"));
  EXPECT_EQ(classify(balls_and_balloons, {whole, ball_part}, -0.4), Names{})
      << "the whole, a trashcan nobody asked for, still makes its ball part ambiguous";
  // Asked for one type only, the blob is read against that model alone.
  NodeHarness trashcans = classifier(json::parse(R"([{"type": "trashcan", "color": "blue"}])"));
  EXPECT_EQ(classify(trashcans, {whole, ball_part}, -0.4), Names{"trashcan/blue"});
}

TEST_F(ClassifyObjectsTest, TheObjectListChangesLive) {
  NodeHarness h = classifier(json::parse(R"([{"type": "ball", "color": "red"}])"));
  const Blobs blobs{make_blob("red", 500), make_blob("yellow", 500, 2.0, {0, 0, 20, 40})};
  EXPECT_EQ(classify(h, blobs, -0.4), Names{"ball/red"});
  h.set_param("objects", json::parse(R"([{"type": "trashcan", "color": "yellow"}])"));
  EXPECT_EQ(classify(h, blobs, -0.4), Names{"trashcan/yellow"});
  // A bad list is refused as a whole and the last good one stays.
  EXPECT_THROW(h.set_param("objects", json::parse(R"([{"type": "teapot"}])")), ConfigError);
  EXPECT_EQ(classify(h, blobs, -0.4), Names{"trashcan/yellow"});
}

TEST_F(ClassifyObjectsTest, ObjectFoundEventsCarryTheObject) {
  NodeHarness h = classifier(json::parse(R"([{"type": "ball", "color": "red"}])"));
  classify(h, {make_blob("red", 500), make_blob("blue", 500), make_blob("red", 600)}, -0.4);
  ASSERT_EQ(h.events().size(), 2u);
  EXPECT_EQ(h.events()[0].name, "object.found");
  EXPECT_EQ(h.events()[0].payload["type"], "ball");
  EXPECT_EQ(h.events()[0].payload["color"], "red");
  EXPECT_EQ(h.events()[1].payload["size"], 600);
  EXPECT_FALSE(h.events()[0].payload.contains("pos3d")) << "no robot description: no position";
  classify(h, {make_blob("blue", 500)}, -0.4);
  EXPECT_TRUE(h.events().empty());
}

TEST_F(ClassifyObjectsTest, BadParametersAreConfigurationErrors) {
  EXPECT_THROW(classifier(json::parse(R"([{"type": "ball", "color": "mauve"}])")), ConfigError);
  EXPECT_THROW(NodeHarness(builtin_registry(), "classify.objects", {{"models", (dir_ / "none.json").string()}}),
               ConfigError);
  EXPECT_THROW(classifier(json::array(), {{"robot", (dir_ / "none.json").string()}}), ConfigError);
}

TEST_F(ClassifyObjectsTest, PositionFromTheFloorPointUnderTheBlob) {
  NodeHarness h =
      classifier(json::parse(R"([{"type": "ball"}])"), {{"robot", FOVEA_SOURCE_DIR "/graphs/robots/b21.json"}});
  // Bottom centre of this bbox is the principal point (319.5, 239.5): the object stands where
  // the optical axis meets the floor, straight ahead of the robot at (1, 2) heading +y.
  const Pose pose = base_pose(1, 2, std::numbers::pi / 2, 0, -0.5);
  h.push_packet("blobs", posed_packet(Blobs{make_blob("red", 500, 1.1, {300, 200, 40, 40})}, pose));
  ASSERT_TRUE(h.step()) << h.error();
  const Objects& out = *h.out<Objects>("objects");
  ASSERT_EQ(out.size(), 1u);
  const Object& o = out[0];
  ASSERT_TRUE(o.pos3d && o.distance && o.pos2d);
  RobotDescription robot;
  ASSERT_TRUE(load_robot_description(FOVEA_SOURCE_DIR "/graphs/robots/b21.json", robot).empty());
  const Eigen::Vector3d camera = camera_centre(*camera_view(robot, pose));
  EXPECT_NEAR((*o.pos3d)[2], 0, 1e-9);
  // Camera 0 is the left one, baseline/2 = 0.06 m left of the PTU (here: towards -x).
  EXPECT_NEAR((*o.pos3d)[0], camera.x(), 1e-6) << "straight ahead of the camera along +y";
  EXPECT_NEAR(camera.x(), 1 - 0.06, 1e-9);
  EXPECT_GT((*o.pos3d)[1], 2);
  // On the optical axis the depth is the camera's height over the sine of the depression.
  EXPECT_NEAR(*o.distance, camera.z() / std::sin(0.5), 1e-6);
  // In the base frame (x along world +y, y along world -x):
  const double ahead = (*o.pos3d)[1] - 2, left = 1 - (*o.pos3d)[0];
  EXPECT_NEAR((*o.pos2d)[0], std::atan2(left, ahead), 1e-9);
  EXPECT_NEAR((*o.pos2d)[1], std::hypot(left, ahead), 1e-9);
  EXPECT_EQ(h.events().at(0).payload["pos3d"].size(), 3u);
}

}  // namespace
}  // namespace fovea::testing
