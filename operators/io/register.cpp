#include "operators/register.hpp"

namespace fovea {

void register_io_operators(Registry& r) { (void)r; }

}  // namespace fovea
