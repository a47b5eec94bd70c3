#include "operators/classify/objects.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_classify_operators(Registry& r) { r.add<ops::ClassifyObjects>(); }

}  // namespace fovea
