#include "operators/morph/filter.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_morph_operators(Registry& r) { r.add<ops::MorphFilter>(); }

}  // namespace fovea
