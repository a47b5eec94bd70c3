#include "operators/io/image_folder.hpp"
#include "operators/io/image_writer.hpp"
#include "operators/io/jsonl_sink.hpp"
#include "operators/io/video.hpp"
#include "operators/register.hpp"

namespace fovea {

void register_io_operators(Registry& r) {
  r.add<ops::ImageFolder>();
  r.add<ops::VideoSource>();
  r.add<ops::ImageWriter>();
  r.add<ops::JsonlSink>();
}

}  // namespace fovea
