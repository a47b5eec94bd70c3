#include "operators/objects/database.hpp"
#include "operators/objects/goal.hpp"
#include "operators/objects/select.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_objects_operators(Registry& r) {
  r.add<ops::ObjectsDatabase>();
  r.add<ops::ObjectSelect>();
  r.add<ops::ObjectGoal>();
}

}  // namespace fovea
