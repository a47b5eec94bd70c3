// Fuzz target for the control protocol's request parser (DESIGN §8, §12): any bytes, split into
// lines with the size limit, give a request or an error reply; typed argument reads give a value
// or a bad_request; nothing crashes, hangs, leaks or throws anything else.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "engine/control_protocol.hpp"

namespace {

using fovea::control::Args;
using fovea::control::ControlError;

void read_args(const fovea::json& args) {
  Args a(args);
  try {
    (void)a.opt_string("node");
    (void)a.flag("dry_run");
    (void)a.integer("waves", 1, 1, 1'000'000);
    (void)a.strings("patterns");
    (void)a.object("params");
    a.only({"node", "dry_run", "waves", "patterns", "params"});
  } catch (const ControlError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  // A small limit so the fuzzer reaches the too-long path with short inputs.
  fovea::control::LineFramer framer(4096);
  auto on_line = [](std::string_view line) {
    fovea::control::ParseResult r = fovea::control::parse_request(line);
    if (r.request) {
      read_args(r.request->args);
      (void)fovea::control::encode_line(fovea::control::ok_reply(r.request->id, r.request->args));
    } else {
      (void)fovea::control::encode_line(fovea::control::error_reply(r.id, *r.error));
    }
  };
  fovea::control::LineFramer::Handlers h{on_line, [] {}};
  // Feed in two pieces, so lines split across reads are covered too.
  size_t half = size / 2;
  framer.feed(bytes.substr(0, half), h);
  framer.feed(bytes.substr(half), h);
  framer.finish(h);
  return 0;
}
