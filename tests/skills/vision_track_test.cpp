// track as a behaviour switch in the simulator (issue 6, done-when 2): search-object identifies
// a red ball, then track holds it with the PTU while it rolls across the view (scripted
// move_object events every frame, 0.5 m/s), beyond the half field of view the camera had at the
// start. The ball keeps its identifier in every frame and its position is streamed every frame.
#include <cstdio>

#include "tests/skills/vision_scenario.hpp"

namespace fovea::testing {
namespace {

using VisionTrack = VisionScenario;

constexpr double kRollStart = 2.0, kRollEnd = 6.4;  // s
constexpr double kFromY = 2.4, kToY = 4.6, kX = 3.0;

// The ball rolls along x = 3 from y = 2.4 (17° right of the start gaze) to 4.6 (39° left; the
// camera's half field of view is 31°), one move per 0.1 s.
std::string rolling_ball() {
  std::string ev = R"(, "events": [)";
  const int steps = 44;
  for (int k = 1; k <= steps; ++k) {
    const double t = kRollStart + (kRollEnd - kRollStart) * k / steps, y = kFromY + (kToY - kFromY) * k / steps;
    char line[128];
    std::snprintf(line, sizeof line, R"(%s{"at": %.3f, "do": "move_object", "object": "red", "to": [%.3f, %.3f]})",
                  k > 1 ? ", " : "", t, kX, y);
    ev += line;
  }
  return ev + "]";
}

std::vector<skills::SkillBinding> with_probe() {
  auto b = vision_skills();
  for (auto& s : b)
    if (s.name == "track") s.behaviour = source() / "tests" / "skills" / "data" / "track_probe.json";
  return b;
}

TEST_F(VisionTrack, KeepsTheIdentifierOfARollingBall) {
  start(room_scenario(R"({"name": "red", "type": "ball", "color": "red", "pos": [3.0, 2.4], "diameter": 0.22})",
                      rolling_ball()),
        with_probe());
  std::string id;
  uint64_t track = 0;
  double tracking_from = 0;
  run(kRollEnd + 0.5,
      [&](int64_t waves) {
        if (waves == 1) activate("search-object", json::array({"ball", "red"}));
        if (track == 0 && event("search.finished")) {
          id = event("search.finished")->payload["ids"][0];
          track = activate("track", by_id(id));
          tracking_from = now_;
        }
      },
      [&] { return false; });
  ASSERT_FALSE(id.empty()) << "search found no red ball";
  ASSERT_LT(tracking_from, kRollStart) << "tracking must start before the ball rolls";
  EXPECT_FALSE(event("object.lost", track));
  EXPECT_EQ(server_->active(), std::vector<uint64_t>{track}) << "track runs until it is deactivated";

  // The identifier is kept: no other red ball was asserted, the ball's entry never retracted.
  for (const auto& e : kb_) {
    if (e.name == "kb.assert" && e.payload["color"] == "red") {
      EXPECT_EQ(e.payload["id"], id) << e.payload.dump();
    }
    if (e.name == "kb.retract") {
      EXPECT_NE(e.payload["id"], id) << e.payload.dump();
    }
  }
  EXPECT_TRUE(holds(id));

  // Every frame while it rolls: the ball is seen with its identifier where it is, and its blob is
  // streamed on select.target (the position updates).
  int frames = 0;
  double min_y = 1e9, max_y = -1e9;
  for (const auto& p : Collector::get().packets("track.seen")) {
    const double t = p.meta().stamp;
    if (t < kRollStart || t > kRollEnd) continue;
    ++frames;
    const json seen = p.value_json();
    ASSERT_EQ(seen.size(), 1u) << "t = " << t << ": " << seen.dump();
    EXPECT_EQ(seen[0]["id"], id) << "t = " << t;
    // The foot point of the ball's blob lies on its near side, about a radius from its centre.
    EXPECT_LT(distance_to(seen[0]["pos3d"], "red", t), 0.3) << "t = " << t;
    min_y = std::min(min_y, seen[0]["pos3d"][1].get<double>());
    max_y = std::max(max_y, seen[0]["pos3d"][1].get<double>());
  }
  EXPECT_GE(frames, 20);
  EXPECT_GT(max_y - min_y, 1.8) << "the positions follow the roll of 2.2 m";
  int targets = 0;
  for (const auto& p : Collector::get().packets("track.target"))
    if (p.meta().stamp >= kRollStart && p.meta().stamp <= kRollEnd) {
      EXPECT_EQ(p.value_json().size(), 1u) << "t = " << p.meta().stamp;
      ++targets;
    }
  EXPECT_EQ(targets, frames);
  // The PTU followed: the ball ends 39° left of the start gaze, beyond the half field of view.
  EXPECT_GT(world_->robot_at(now_).ptu.pan, 0.3);
}

}  // namespace
}  // namespace fovea::testing
