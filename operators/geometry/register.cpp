#include "operators/geometry/gaze.hpp"
#include "operators/geometry/gaze_sweep.hpp"
#include "operators/geometry/mono_distance.hpp"
#include "operators/geometry/stereo_distance.hpp"
#include "operators/register.hpp"

namespace fovea {

// Gaze holding and sweeping, the person's distance (paper §3.4, §4.4).
void register_geometry_operators(Registry& r) {
  r.add<ops::GazeController>();
  r.add<ops::GazeSweep>();
  r.add<ops::StereoDistance>();
  r.add<ops::MonoDistance>();
}

}  // namespace fovea
