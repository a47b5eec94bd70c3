#pragma once
// A scenario file (JSON, `"fovea_scenario": 1`): the world (rooms, walls, doors, lights, objects,
// persons), the robot (description, start pose, scripted drive and gaze commands), the camera
// set-up (rate, exposure, noise) and scripted events. docs/simulation.md is the reference.
// Units SI, frames REP 103 (x forward, y left, z up); colours as names or [r, g, b] 0–255.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "engine/diagnostic.hpp"
#include "engine/types.hpp"
#include "robot/robot_description.hpp"

namespace fovea::sim {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Color = Eigen::Vector3d;  // linear B, G, R in [0, 1]

inline constexpr int kScenarioFormatVersion = 1;

struct Room {
  std::string name;
  Vec2 min, max;  // axis-aligned floor rectangle; its four walls are generated unless "walls": false
  Color floor;
};

struct Wall {
  Vec2 a, b;
  double height = 2.5, thickness = 0.1;
  Color color;
};

struct Door {
  Vec2 at;  // cuts every wall that passes within half a thickness of this point
  double width = 0.9;
};

struct Light {
  enum class Kind { lamp, window };
  std::string name;
  Kind kind = Kind::lamp;
  Vec3 pos;
  Vec2 normal{1, 0};                 // windows: direction into the room
  double width = 1.2, height = 1.0;  // windows: the bright panel drawn on the wall
  double intensity = 1;
  double range = 4;  // distance (m) at which a lamp's light has fallen to half
};

// ball, cylinder, trashcan, bottle, block, palette, table.
struct Object {
  std::string name, type, color_name;
  Color color;
  Vec2 pos;
  double z = 0;  // height of the object's bottom (on a table: the table's height)
  double yaw = 0;
  Vec3 size;  // ball: diameter; cylinder-like: diameter, height; box-like: length, width, height
  bool emissive = false;
};

struct Person {
  std::string name;
  std::vector<Color> shirt;  // one or two colours (upper, lower half of the torso)
  std::vector<std::string> shirt_names;
  Color trousers, skin;
  double height = 1.75, speed = 1.0;
  double enter = 0;   // time the person appears at the first waypoint
  bool exit = false;  // disappears at the last waypoint (else stays there)
  bool loop = false;  // walks the path round and round
  std::vector<Vec2> path;
};

// A scripted change of the world: light_off, light_on, move_object, remove_object.
struct ScriptedEvent {
  double at = 0;
  std::string action, target;
  Vec2 to = Vec2::Zero();
};

struct DriveCommand {
  double at = 0;
  Twist twist;
};
struct GazeCommand {
  double at = 0;
  PtuCmd cmd;
};

struct CameraSetup {
  double rate = 10;        // frames per second
  double exposure = 0.02;  // s, for motion blur
  double noise = 2;        // sensor noise, standard deviation in grey levels
};

struct Scenario {
  std::string file, name, doc;
  uint64_t seed = 1;
  double duration = 60;
  fovea::RobotDescription robot;
  BasePose start;
  double start_pan = 0, start_tilt = 0;
  std::vector<DriveCommand> drive;
  std::vector<GazeCommand> gaze;
  CameraSetup camera;
  double ambient = 0.35;
  Color floor_color, ceiling_color;
  double ceiling_height = 2.5;
  std::vector<Room> rooms;
  std::vector<Wall> walls;  // explicit walls and the rooms' walls, doors already cut
  std::vector<Door> doors;
  std::vector<Light> lights;
  std::vector<Object> objects;
  std::vector<Person> persons;
  std::vector<ScriptedEvent> events;  // sorted by time
};

struct ScenarioResult {
  Scenario scenario;
  Diagnostics errors;
  bool ok() const { return errors.empty(); }
};

// Reads a scenario and the robot description it names. Every problem is reported with the file,
// the JSON pointer and, for syntax errors, line and column.
ScenarioResult load_scenario(const std::filesystem::path& file);
ScenarioResult load_scenario_text(std::string_view text, const std::string& file_name,
                                  const std::filesystem::path& base_dir);

// Named colours of scenario files (red, green, blue, yellow, ...), linear BGR.
std::optional<Color> named_color(const std::string& name);

}  // namespace fovea::sim
