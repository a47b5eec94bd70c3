#pragma once
// Explicit registration lists, one function per operator group (STYLE §4).

#include "engine/registry.hpp"

namespace fovea {

void register_io_operators(Registry& r);
void register_color_operators(Registry& r);
void register_morph_operators(Registry& r);
void register_flow_operators(Registry& r);
void register_draw_operators(Registry& r);
void register_color_model_operators(Registry& r);
void register_blob_operators(Registry& r);
void register_classify_operators(Registry& r);
void register_objects_operators(Registry& r);
void register_edge_operators(Registry& r);
void register_track_operators(Registry& r);
void register_geometry_operators(Registry& r);

// Every operator group of this library.
void register_builtin_operators(Registry& r);

}  // namespace fovea
