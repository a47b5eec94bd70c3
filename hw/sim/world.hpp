#pragma once
// The simulated world of one scenario: static geometry, objects and persons as functions of time,
// scripted events, and the robot's devices (differential-drive base and PTU), which advance
// lazily on the engine's virtual clock to the time they are asked about. Thread-safe; in the
// runtime's deterministic mode the questions arrive in stamp order, so every run is the same.

#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "engine/packet.hpp"
#include "engine/types.hpp"
#include "hw/sim/diff_drive.hpp"
#include "hw/sim/ptu_dynamics.hpp"
#include "hw/sim/scenario.hpp"
#include "hw/sim/scene.hpp"

namespace fovea::sim {

// Something that happened in the world (a person entered, a light went off, the base bumped).
struct WorldEvent {
  double at = 0;
  std::string name;  // sim.person_enters, sim.person_leaves, sim.light_off, sim.light_on, sim.object_moved, ...
  json payload = json::object();
};

struct RobotState {
  BasePose pose;      // true pose in the world
  BasePose odometry;  // what the base reports
  PtuState ptu;
  double time = 0;
};

struct PersonPose {
  Vec2 pos;
  double heading = 0;
};

class World {
 public:
  explicit World(Scenario scenario);

  const Scenario& scenario() const { return s_; }
  const fovea::RobotDescription& robot() const { return s_.robot; }
  uint64_t seed() const { return s_.seed; }
  // How long the scenario runs (s); sim.camera ends its stream there. `fovea sim --seconds` sets it.
  double duration() const;
  void set_duration(double seconds);

  // ---- robot devices (advance to t first; t earlier than the devices' time reads the current state)
  RobotState robot_at(double t);
  // An external controller (an hw.base / hw.ptu node with the sim back-end) takes over from the
  // scenario's drive or gaze script with its first command.
  void command_base(const Twist& cmd, double t);
  void command_ptu(const PtuCmd& cmd, double t);

  // ---- the world at time t (pure functions of t)
  Scene scene_at(double t) const;
  std::optional<PersonPose> person_at(size_t index, double t) const;
  // Object i's position at t, or nullopt after it was removed.
  std::optional<Vec2> object_at(size_t index, double t) const;
  bool light_on(size_t index, double t) const;
  // Scripted events and persons entering or leaving, sorted by time.
  const std::vector<WorldEvent>& timeline() const { return timeline_; }
  // Events the devices raised while advancing (collisions), taken out once.
  std::vector<WorldEvent> take_device_events();

  // Camera `camera` (0 left, 1 right) in the world for a robot state: columns are the optical axes.
  Eigen::Isometry3d camera_pose(const RobotState& r, int camera) const;
  Eigen::Isometry3d camera_pose(const BasePose& base, const PtuState& ptu, int camera) const;
  // One laser sweep at the robot state, noise drawn from (seed, seq).
  Scan laser_scan(const RobotState& r, int64_t seq) const;

 private:
  void advance_locked(double t);
  bool blocked(const BasePose& p, double t) const;
  Scenario s_;
  std::vector<Primitive> static_;  // walls and window panels
  std::vector<WorldEvent> timeline_;
  mutable std::mutex mu_;
  double duration_;
  DiffDriveBase base_;
  PtuDynamics ptu_;
  size_t next_drive_ = 0, next_gaze_ = 0;
  bool base_external_ = false, ptu_external_ = false;
  std::vector<WorldEvent> device_events_;
};

// Stable 64-bit mixing for seeds (FNV-1a over the bytes, then splitmix64): same value on every
// platform and build, unlike std::hash.
uint64_t mix_seed(uint64_t seed, std::string_view text, int64_t a = 0, int64_t b = 0);

}  // namespace fovea::sim
