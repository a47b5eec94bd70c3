#include "engine/control_protocol.hpp"

#include <algorithm>
#include <array>
#include <limits>

#include "engine/graph.hpp"

namespace fovea::control {

namespace {

constexpr std::array<const char*, 10> kCodeNames = {"parse_error",   "bad_request", "unknown_op", "not_found",
                                                    "invalid_graph", "conflict",    "forbidden",  "too_large",
                                                    "unauthorized",  "internal"};

// nlohmann parses iteratively, but copying, comparing and dumping a value recurse: a request line
// of a million '[' must be refused before it becomes a DOM. Graph files nest a handful of levels.
constexpr int kMaxDepth = 64;

// Nesting depth of the JSON text, counting brackets outside strings; stops early past `limit`.
int nesting_depth(std::string_view text, int limit) {
  int depth = 0, max_depth = 0;
  bool in_string = false, escaped = false;
  for (char c : text) {
    if (in_string) {
      if (escaped) escaped = false;
      else if (c == '\\') escaped = true;
      else if (c == '"') in_string = false;
      continue;
    }
    if (c == '"') in_string = true;
    else if (c == '[' || c == '{') {
      max_depth = std::max(max_depth, ++depth);
      if (max_depth > limit) return max_depth;
    } else if (c == ']' || c == '}') --depth;
  }
  return max_depth;
}

std::string type_name(const json& v) { return v.type_name(); }

}  // namespace

const char* to_string(Code c) { return kCodeNames[static_cast<size_t>(c)]; }

Code code_from_string(std::string_view s) {
  for (size_t i = 0; i < kCodeNames.size(); ++i)
    if (s == kCodeNames[i]) return static_cast<Code>(i);
  return Code::internal;
}

ParseResult parse_request(std::string_view line) {
  ParseResult r;
  auto fail = [&](Code c, std::string message, std::string path = {}) {
    r.error = ControlError(c, message, std::move(path));
    return r;
  };
  if (nesting_depth(line, kMaxDepth) > kMaxDepth)
    return fail(Code::parse_error,
                "the request nests arrays and objects deeper than " + std::to_string(kMaxDepth) + " levels");
  // One strict pass: a syntax error is reported with an empty pointer, a duplicate key with its own.
  json j;
  std::vector<JsonError> errs;
  if (!parse_json_strict(line, j, errs)) {
    auto syntax = std::find_if(errs.begin(), errs.end(), [](const JsonError& e) { return e.pointer.empty(); });
    if (syntax != errs.end() || errs.empty()) {
      std::string why = syntax == errs.end() ? "not valid JSON" : syntax->message;
      if (syntax != errs.end() && syntax->column > 0) why += " (column " + std::to_string(syntax->column) + ")";
      return fail(Code::parse_error, why);
    }
    ParseResult dup = request_from_json(std::move(j));  // for the id only
    r.id = dup.request ? dup.request->id : dup.id;
    const JsonError& e = errs.front();
    return fail(Code::bad_request, e.message, e.pointer);
  }
  return request_from_json(std::move(j));
}

ParseResult request_from_json(json j) {
  ParseResult r;
  // The id is usable as soon as the value is an object with a number or string id, so even a
  // request with a bad op gets its error under its own id.
  if (j.is_object()) {
    auto id = j.find("id");
    if (id != j.end() && (id->is_number() || id->is_string())) r.id = *id;
  }
  auto fail = [&](Code c, std::string message, std::string path = {}) {
    r.error = ControlError(c, message, std::move(path));
    return r;
  };
  if (!j.is_object()) return fail(Code::bad_request, "a request is a JSON object, not " + type_name(j));
  for (const auto& [key, value] : j.items()) {
    if (key != "id" && key != "op" && key != "args")
      return fail(Code::bad_request, "unknown request field \"" + key + "\" (a request has id, op and args)",
                  "/" + pointer_escape(key));
  }
  Request req;
  if (auto id = j.find("id"); id != j.end()) {
    if (!id->is_number() && !id->is_string() && !id->is_null())
      return fail(Code::bad_request, "\"id\" must be a number or a string, not " + type_name(*id), "/id");
    req.id = *id;
  }
  auto op = j.find("op");
  if (op == j.end()) return fail(Code::bad_request, "the request has no \"op\"", "/op");
  if (!op->is_string()) return fail(Code::bad_request, "\"op\" must be a string, not " + type_name(*op), "/op");
  req.op = op->get<std::string>();
  if (auto args = j.find("args"); args != j.end()) {
    if (!args->is_object() && !args->is_null())
      return fail(Code::bad_request, "\"args\" must be an object, not " + type_name(*args), "/args");
    if (args->is_object()) req.args = std::move(*args);
  }
  r.request = std::move(req);
  return r;
}

json ok_reply(const json& id, json result) { return {{"id", id}, {"ok", true}, {"result", std::move(result)}}; }

json error_reply(const json& id, Code code, const std::string& message, const std::string& path, const json& detail) {
  json err = {{"code", to_string(code)}, {"message", message}};
  if (!path.empty()) err["path"] = path;
  if (detail.is_object())
    for (const auto& [k, v] : detail.items())
      if (!err.contains(k)) err[k] = v;
  return {{"id", id}, {"ok", false}, {"error", std::move(err)}};
}

json error_reply(const json& id, const ControlError& e) { return error_reply(id, e.code, e.what(), e.path, e.detail); }

json event_message(const Event& e) { return to_json(e); }

std::string encode_line(const json& message) {
  std::string s = message.dump(-1, ' ', false, json::error_handler_t::replace);
  s += '\n';
  return s;
}

// ---- Args ----

namespace {

std::string arg_path(const char* key) { return std::string("/args/") + key; }

[[noreturn]] void wrong_type(const char* key, const char* want, const json& got) {
  throw ControlError(Code::bad_request,
                     std::string("argument \"") + key + "\" must be " + want + ", not " + type_name(got),
                     arg_path(key));
}

[[noreturn]] void missing(const char* key, const char* want) {
  throw ControlError(Code::bad_request, std::string("missing argument \"") + key + "\" (" + want + ")", arg_path(key));
}

}  // namespace

bool Args::has(const char* key) const { return args_.contains(key) && !args_.at(key).is_null(); }

std::string Args::string(const char* key) const {
  auto s = opt_string(key);
  if (!s) missing(key, "a string");
  if (s->empty())
    throw ControlError(Code::bad_request, std::string("argument \"") + key + "\" is empty", arg_path(key));
  return *s;
}

std::optional<std::string> Args::opt_string(const char* key) const {
  if (!has(key)) return std::nullopt;
  const json& v = args_.at(key);
  if (!v.is_string()) wrong_type(key, "a string", v);
  return v.get<std::string>();
}

bool Args::flag(const char* key, bool fallback) const {
  if (!has(key)) return fallback;
  const json& v = args_.at(key);
  if (!v.is_boolean()) wrong_type(key, "true or false", v);
  return v.get<bool>();
}

int64_t Args::integer(const char* key, int64_t fallback, int64_t lo, int64_t hi) const {
  if (!has(key)) return fallback;
  const json& v = args_.at(key);
  if (!v.is_number_integer()) wrong_type(key, "an integer", v);
  if (v.is_number_unsigned() && v.get<uint64_t>() > static_cast<uint64_t>(std::numeric_limits<int64_t>::max()))
    wrong_type(key, "an integer in range", v);
  int64_t n = v.get<int64_t>();
  if (n < lo || n > hi)
    throw ControlError(Code::bad_request,
                       std::string("argument \"") + key + "\" must lie in [" + std::to_string(lo) + ", " +
                           std::to_string(hi) + "], not " + std::to_string(n),
                       arg_path(key));
  return n;
}

const json& Args::value(const char* key) const {
  if (!args_.contains(key)) missing(key, "a JSON value");
  return args_.at(key);
}

const json* Args::object(const char* key) const {
  if (!has(key)) return nullptr;
  const json& v = args_.at(key);
  if (!v.is_object()) wrong_type(key, "an object", v);
  return &v;
}

const json& Args::array(const char* key) const {
  if (!has(key)) missing(key, "an array");
  const json& v = args_.at(key);
  if (!v.is_array()) wrong_type(key, "an array", v);
  return v;
}

std::vector<std::string> Args::strings(const char* key) const {
  std::vector<std::string> out;
  if (!has(key)) return out;
  const json& v = args_.at(key);
  if (v.is_string()) {
    out.push_back(v.get<std::string>());
    return out;
  }
  if (!v.is_array()) wrong_type(key, "a string or an array of strings", v);
  for (size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string())
      throw ControlError(Code::bad_request,
                         std::string("argument \"") + key + "\" must hold strings only, not " + type_name(v[i]),
                         arg_path(key) + "/" + std::to_string(i));
    out.push_back(v[i].get<std::string>());
  }
  return out;
}

void Args::only(std::initializer_list<const char*> known) const {
  for (const auto& item : args_.items()) {
    const std::string& key = item.key();
    bool ok = std::any_of(known.begin(), known.end(), [&](const char* k) { return key == k; });
    if (!ok) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      throw ControlError(Code::bad_request,
                         "unknown argument \"" + key + "\"" +
                             (list.empty() ? " (this op takes none)" : " (this op takes " + list + ")"),
                         "/args/" + pointer_escape(key));
    }
  }
}

// ---- LineFramer ----

void LineFramer::feed(std::string_view bytes, const Handlers& h) {
  while (!bytes.empty()) {
    size_t nl = bytes.find('\n');
    std::string_view chunk = bytes.substr(0, nl);
    bool complete = nl != std::string_view::npos;
    bytes = complete ? bytes.substr(nl + 1) : std::string_view{};
    if (discarding_) {
      if (complete) discarding_ = false;
      continue;
    }
    // A '\r' before the '\n' is not counted: it is dropped below.
    size_t limit = max_ + ((complete && !chunk.empty() && chunk.back() == '\r') ? 1 : 0);
    if (buf_.size() + chunk.size() > limit) {
      buf_.clear();
      buf_.shrink_to_fit();
      discarding_ = !complete;
      h.too_long();
      continue;
    }
    if (!complete) {
      buf_.append(chunk);
      continue;
    }
    std::string_view line = chunk;
    if (!buf_.empty()) {
      buf_.append(chunk);
      line = buf_;
    }
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    h.line(line);
    buf_.clear();
  }
}

void LineFramer::finish(const Handlers& h) {
  if (!discarding_ && !buf_.empty()) {
    std::string line = std::move(buf_);
    buf_.clear();
    if (line.back() == '\r') line.pop_back();
    h.line(line);
  }
  buf_.clear();
  discarding_ = false;
}

}  // namespace fovea::control
