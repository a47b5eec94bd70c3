#include "operators/register.hpp"

namespace fovea {

void register_builtin_operators(Registry& r) {
  register_io_operators(r);
  register_color_operators(r);
  register_morph_operators(r);
  register_flow_operators(r);
  register_draw_operators(r);
  register_color_model_operators(r);
  register_blob_operators(r);
  register_classify_operators(r);
  register_objects_operators(r);
  register_edge_operators(r);
  register_track_operators(r);
  register_geometry_operators(r);
}

}  // namespace fovea
