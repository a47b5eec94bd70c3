#include "operators/blob/extract.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_blob_operators(Registry& r) { r.add<ops::BlobExtract>(); }

}  // namespace fovea
