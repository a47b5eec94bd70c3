#include "operators/objects/database.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_objects_operators(Registry& r) { r.add<ops::ObjectsDatabase>(); }

}  // namespace fovea
