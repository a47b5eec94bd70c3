#include "operators/draw/overlay.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_draw_operators(Registry& r) { r.add<ops::Overlay>(); }

}  // namespace fovea
