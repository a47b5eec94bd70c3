// Fuzz target for the PTU-D46 reply parser (hw/serial/ptu_protocol.hpp, DESIGN §12): any bytes
// from the serial line, fed in arbitrary pieces with echoes expected in between, give replies
// (ok, error, limit, garbage) within the reply-size bound; the number readers give a value or
// nothing; nothing crashes, hangs or grows without bound.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string_view>
#include <vector>

#include "hw/serial/ptu_protocol.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using fovea::hw::ptu::ReplyItem;
  std::string_view bytes(reinterpret_cast<const char*>(data), size);
  fovea::hw::ptu::ReplyParser parser;
  std::vector<ReplyItem> out;
  // The first byte picks how the line is cut into reads; echoes of real commands are expected
  // now and then, as the back-end does before each reply.
  const size_t piece = size ? 1 + static_cast<uint8_t>(bytes[0]) % 17 : 1;
  static constexpr std::string_view kCommands[] = {"PP", "TP-500", "PR", "V", "PO12"};
  size_t n = 0;
  for (size_t at = 0; at < bytes.size(); at += piece, ++n) {
    if (n % 3 == 0) parser.expect_echo(kCommands[n % 5]);
    parser.feed(bytes.substr(at, piece), out);
    if (parser.buffered() > fovea::hw::ptu::ReplyParser::kMaxReply + piece) std::abort();
  }
  parser.flush(out);
  if (parser.buffered() != 0) std::abort();
  for (const ReplyItem& r : out) {
    if (r.kind == ReplyItem::Kind::limit && r.axis != 'P' && r.axis != 'T') std::abort();
    (void)fovea::hw::ptu::first_number(r.text);
    (void)fovea::hw::ptu::parse_steps(r.text);
    (void)fovea::hw::ptu::printable(r.text);
  }
  return 0;
}
