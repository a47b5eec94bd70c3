#include "operators/color/convert.hpp"
#include "operators/color/threshold.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_color_operators(Registry& r) {
  r.add<ops::ColorConvert>();
  r.add<ops::ColorThreshold>();
}

}  // namespace fovea
