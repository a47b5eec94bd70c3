#include "operators/register.hpp"

namespace fovea {

void register_flow_operators(Registry& r) { (void)r; }

}  // namespace fovea
