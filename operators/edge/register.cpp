#include "operators/edge/canny.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_edge_operators(Registry& r) { r.add<ops::EdgeCanny>(); }

}  // namespace fovea
