#pragma once
// The recognition benchmark of the paper's table 1, in the simulator: the robot drives straight
// at a fixed speed with the camera looking sideways and about 30° down at five objects of the
// paper's kinds at different distances from its path, under mixed window and lamp light; 10 s of
// frames at 10 Hz with motion blur from the speed over a fixed exposure. Each run places the
// objects from its own seed. An object counts as recognised when the graph classified it with
// its type and colour at least once while it was in view (hw/sim/ground_truth.hpp); a classified
// object that is not an object in view of that type and colour is a false classification. A
// second rate counts only the objects seen whole and clear (SpeedResult::whole_in_view).
//
// The scene's noise, blur and lighting are fixed here (kSetup) and are not to be changed to
// raise the score (issue 6): tune the colour table and the model base instead.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "engine/packet.hpp"

namespace fovea {
class Registry;
}

namespace fovea::cli {

struct RecognitionSetup {
  double seconds = 10;     // per run
  double rate = 10;        // frames per second
  double exposure = 0.05;  // s: a fixed shutter, so blur grows with speed
  double noise = 2.5;      // grey levels
  double pan = 1.5708;     // looking left, sideways to the path
  double tilt = -0.52;     // about 30° down
  int objects = 5;
};
inline constexpr RecognitionSetup kSetup{};

// The scenario of one run (JSON text for hw/sim's scenario loader).
json recognition_scenario(double speed, uint64_t seed, const std::string& robot,
                          const RecognitionSetup& setup = kSetup);

inline constexpr double kClearFraction = 0.9;

struct SpeedResult {
  double speed = 0;
  int runs = 0;
  int64_t frames = 0;
  int64_t in_view = 0;     // objects that were in view at least once, over all runs
  int64_t recognised = 0;  // of those, classified correctly at least once
  // Objects seen whole and clear at least once: inside the image with no part cut by its border,
  // at least kClearFraction of the object's sample points unoccluded (ground_truth.hpp). A
  // restrictive classifier omits what it sees only in part; this rate says how often it
  // recognised what it could see entirely.
  int64_t whole_in_view = 0;
  int64_t whole_recognised = 0;       // of those, classified correctly at least once (in any frame)
  int64_t false_classifications = 0;  // classified objects matching no object in view
  double ms_per_frame = 0;            // the graph's wall time per frame (rendering included)
  std::vector<std::string> examples;  // first few false classifications, for the report
  double rate() const { return in_view ? static_cast<double>(recognised) / static_cast<double>(in_view) : 0; }
  double whole_rate() const {
    return whole_in_view ? static_cast<double>(whole_recognised) / static_cast<double>(whole_in_view) : 0;
  }
};

struct RecognitionOptions {
  std::filesystem::path graph;    // the recognition graph (sim.camera → ... → an `objects` jsonl sink)
  std::filesystem::path scratch;  // each run's files go to a folder of the process's own in it
  std::filesystem::path robot;  // robot description (absolute); empty: graphs/robots/b21.json beside the graph's folder
  std::vector<double> speeds{0, 0.1, 0.2, 0.3};
  int runs = 160;
  uint64_t seed = 1;           // layout family: run r of speed i has seed·1000003 + i·10007 + r
  int first_run = 0;           // runs first_run … first_run + runs − 1 (to split one benchmark over processes)
  std::filesystem::path dump;  // non-empty: keep each run's scenario, ground truth and graph output here
  std::function<void(const std::string&)> progress;  // one line per finished run (may be empty)
};

// Runs every speed; throws std::runtime_error naming the run when the graph or a scenario fails.
std::vector<SpeedResult> run_recognition(const Registry& registry, const RecognitionOptions& options);

// The table as markdown (docs/) and as one line per speed (the note).
std::string recognition_table(const std::vector<SpeedResult>& results);

}  // namespace fovea::cli
