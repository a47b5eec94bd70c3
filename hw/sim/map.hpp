#pragma once
// The top-down map picture `fovea sim` writes: rooms, walls, doors (gaps), lamps and windows,
// objects in their colours, each person's path in the colour of their shirt, and the robot's path
// with its footprint at the start (hollow) and at the end (filled, with its heading).

#include <vector>

#include <opencv2/core.hpp>

#include "engine/types.hpp"
#include "hw/sim/world.hpp"

namespace fovea::sim {

// `robot_path`: true base poses over the run; persons are drawn over [0, until].
cv::Mat draw_map(const World& world, const std::vector<BasePose>& robot_path, double until, double px_per_m = 40);

}  // namespace fovea::sim
