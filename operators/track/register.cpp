#include "operators/register.hpp"
#include "operators/track/color_blob.hpp"
#include "operators/track/foreground.hpp"
#include "operators/track/hausdorff.hpp"
#include "operators/track/person_mask.hpp"

namespace fovea {

void register_track_operators(Registry& r) {
  r.add<ops::ColorBlobTracker>();
  r.add<ops::TrackHausdorff>();
  r.add<ops::PersonMask>();
  r.add<ops::Foreground>();
}

}  // namespace fovea
