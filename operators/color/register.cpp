#include "operators/color/convert.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_color_operators(Registry& r) { r.add<ops::ColorConvert>(); }

}  // namespace fovea
