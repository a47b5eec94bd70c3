#include "operators/geometry/gaze_sweep.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_geometry_operators(Registry& r) { r.add<ops::GazeSweep>(); }

}  // namespace fovea
