#include "operators/register.hpp"

namespace fovea {

void register_builtin_operators(Registry& r) {
  register_io_operators(r);
  register_color_operators(r);
  register_morph_operators(r);
  register_flow_operators(r);
  register_draw_operators(r);
}

}  // namespace fovea
