#include "operators/geometry/gaze.hpp"
#include "operators/geometry/mono_distance.hpp"
#include "operators/geometry/stereo_distance.hpp"
#include "operators/register.hpp"

namespace fovea {

// Gaze holding and the person's distance (paper §4.4).
void register_geometry_operators(Registry& r) {
  r.add<ops::GazeController>();
  r.add<ops::StereoDistance>();
  r.add<ops::MonoDistance>();
}

}  // namespace fovea
