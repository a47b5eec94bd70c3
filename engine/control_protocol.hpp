#pragma once
// The control protocol's wire format (DESIGN §8; docs/control-protocol.md): one JSON object per
// line each way.
//   request  {"id": <number|string>, "op": "<name>", "args": {...}}
//   reply    {"id": <same>, "ok": true, "result": ...}
//            {"id": <same>, "ok": false, "error": {"code", "message", "path"?}}
//   event    {"event": "<name>", "node", "seq", "epoch", "stamp", "payload"}   (no "id")
// This file holds the envelope, the error codes, request parsing with the size limit, typed
// access to arguments, and the line framing. It knows no runtime: the fuzz target drives it alone.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "engine/events.hpp"
#include "engine/packet.hpp"

namespace fovea::control {

// Bumped when a reply or event changes shape incompatibly; `hello` returns it.
inline constexpr int kProtocolVersion = 1;
inline constexpr size_t kDefaultMaxRequest = size_t{1} << 20;  // 1 MiB per request line

enum class Code {
  parse_error,
  bad_request,
  unknown_op,
  not_found,
  invalid_graph,
  conflict,
  forbidden,
  too_large,
  unauthorized,
  internal
};
const char* to_string(Code c);
// The code of a TxResult or other string form; `internal` for a name that is not a code.
Code code_from_string(std::string_view s);

// Thrown by an op (or the argument readers) to end a request with an error reply.
struct ControlError : std::runtime_error {
  ControlError(Code c, const std::string& message, std::string where = {})
      : std::runtime_error(message), code(c), path(std::move(where)) {}
  Code code;
  std::string path;  // JSON pointer into the request or a node id; empty when none applies
  json detail;       // optional extra fields of the error object (e.g. every diagnostic)
};

struct Request {
  json id;  // number or string; null when the request had none
  std::string op;
  json args = json::object();
};

// Parses one request line. Never throws: a line that is not JSON gives `parse_error` with a null
// id; JSON that is not a request gives `bad_request` with the request's id when it had a usable one.
struct ParseResult {
  std::optional<Request> request;
  std::optional<ControlError> error;
  json id;  // the id for the error reply
};
ParseResult parse_request(std::string_view line);
// The same checks on a value already parsed (in-process callers: no text round trip).
ParseResult request_from_json(json request);

json ok_reply(const json& id, json result);
json error_reply(const json& id, Code code, const std::string& message, const std::string& path = {},
                 const json& detail = nullptr);
json error_reply(const json& id, const ControlError& e);
json event_message(const Event& e);  // the pushed-event object (DESIGN §7)
// One line of the wire: compact JSON and '\n'. Invalid UTF-8 in strings is replaced, never thrown.
std::string encode_line(const json& message);

// Typed reading of `args` with errors that name the argument (`/args/node`). Every reader throws
// ControlError(bad_request) for a wrong type and, for required ones, a missing key.
class Args {
 public:
  explicit Args(const json& args) : args_(args) {}
  bool has(const char* key) const;
  std::string string(const char* key) const;  // required, non-empty
  std::optional<std::string> opt_string(const char* key) const;
  bool flag(const char* key, bool fallback = false) const;                           // optional bool
  int64_t integer(const char* key, int64_t fallback, int64_t lo, int64_t hi) const;  // optional
  const json& value(const char* key) const;                                          // required, any JSON
  const json* object(const char* key) const;  // optional object; null when absent
  const json& array(const char* key) const;   // required array
  // A string or an array of strings; empty when absent.
  std::vector<std::string> strings(const char* key) const;
  // Rejects keys not in `known` (a typo like "dryrun" must not be silently ignored).
  void only(std::initializer_list<const char*> known) const;
  const json& raw() const { return args_; }

 private:
  const json& args_;
};

// Splits a byte stream into lines of at most `max_line` bytes (the '\n' not counted; a trailing
// '\r' is dropped). A longer line is reported once as too long when the limit is crossed, and the
// rest of it, up to its '\n', is discarded; the stream then goes on with the next line.
class LineFramer {
 public:
  explicit LineFramer(size_t max_line = kDefaultMaxRequest) : max_(max_line) {}
  struct Handlers {
    std::function<void(std::string_view line)> line;
    std::function<void()> too_long;
  };
  void feed(std::string_view bytes, const Handlers& h);
  // End of stream: a last line without its '\n' is still a line (`printf '{...}' | socat ...`).
  void finish(const Handlers& h);
  // Lines feed() could not finish: bytes held for the next call (0 while discarding).
  size_t buffered() const { return buf_.size(); }
  bool discarding() const { return discarding_; }

 private:
  size_t max_;
  std::string buf_;
  bool discarding_ = false;
};

}  // namespace fovea::control
