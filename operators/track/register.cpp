#include "operators/register.hpp"
#include "operators/track/color_blob.hpp"
#include "operators/track/hausdorff.hpp"

namespace fovea {

void register_track_operators(Registry& r) {
  r.add<ops::ColorBlobTracker>();
  r.add<ops::TrackHausdorff>();
}

}  // namespace fovea
