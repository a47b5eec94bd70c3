#include "operators/flow/gate.hpp"
#include "operators/flow/report.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_flow_operators(Registry& r) {
  r.add<ops::Gate>();
  r.add<ops::Report>();
}

}  // namespace fovea
