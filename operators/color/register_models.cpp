#include "operators/color/backproject.hpp"
#include "operators/color/histogram_model.hpp"
#include "operators/color/ncc_model.hpp"
#include "operators/register.hpp"

namespace fovea {

// Colour models of a tracked person (paper §4.1): NCC rectangle, r–g histogram, backprojection.
void register_color_model_operators(Registry& r) {
  r.add<ops::NccModel>();
  r.add<ops::HistogramModel>();
  r.add<ops::Backproject>();
}

}  // namespace fovea
