#include "operators/register.hpp"
#include "operators/track/color_blob.hpp"

namespace fovea {

void register_track_operators(Registry& r) {
  r.add<ops::ColorBlobTracker>();
}

}  // namespace fovea
