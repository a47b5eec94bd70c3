#pragma once
// Progress line and end-of-run summary for `fovea run` (and later `fovea sim`).

#include <atomic>
#include <chrono>
#include <ostream>
#include <string>

#include "engine/runtime.hpp"

namespace fovea::cli {

// Rewrites one status line on a terminal at most 4 times a second: frames, fps, drops.
class Progress {
 public:
  Progress(Runtime& rt, bool enabled);
  void finish();         // ends the line
  double elapsed() const;

 private:
  Runtime& rt_;
  bool enabled_;
  std::chrono::steady_clock::time_point start_, last_;
  bool printed_ = false;
};

void print_summary(std::ostream& out, Runtime& rt, double seconds);
void write_stats_json(const std::string& path, Runtime& rt, double seconds);

}  // namespace fovea::cli
