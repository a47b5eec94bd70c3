#include "operators/register.hpp"

namespace fovea {

void register_draw_operators(Registry& r) { (void)r; }

}  // namespace fovea
