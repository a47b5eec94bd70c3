#include "operators/register.hpp"

namespace fovea {

void register_blob_operators(Registry& /*r*/) {}

}  // namespace fovea
