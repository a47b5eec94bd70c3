#include "engine/control_client.hpp"

#include <netdb.h>
#include <poll.h>
#include <unistd.h>
#include <sys/socket.h>
#include <sys/un.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <map>
#include <stdexcept>
#include <utility>

namespace fovea::control {

namespace fs = std::filesystem;

ControlClient ControlClient::connect_unix(const fs::path& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  if (path.string().size() >= sizeof addr.sun_path) throw std::runtime_error("socket path too long: " + path.string());
  std::memcpy(addr.sun_path, path.c_str(), path.string().size() + 1);
  int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error(std::string("socket: ") + std::strerror(errno));
  if (connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {  // NOLINT
    std::string why = std::strerror(errno);
    close(fd);
    throw std::runtime_error("cannot connect to " + path.string() + ": " + why);
  }
  return ControlClient(fd);
}

ControlClient ControlClient::connect_tcp(const std::string& host_port) {
  auto colon = host_port.rfind(':');
  if (colon == std::string::npos) throw std::runtime_error("\"" + host_port + "\" is not HOST:PORT");
  std::string host = host_port.substr(0, colon), port = host_port.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[') host = host.substr(1, host.size() - 2);
  addrinfo hints{};
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &res); rc != 0)
    throw std::runtime_error("cannot resolve " + host_port + ": " + gai_strerror(rc));
  int fd = -1;
  std::string why = "no address";
  for (addrinfo* a = res; a; a = a->ai_next) {
    fd = socket(a->ai_family, SOCK_STREAM | SOCK_CLOEXEC, 0);
    if (fd >= 0 && connect(fd, a->ai_addr, a->ai_addrlen) == 0) break;
    why = std::strerror(errno);
    if (fd >= 0) close(fd);
    fd = -1;
  }
  freeaddrinfo(res);
  if (fd < 0) throw std::runtime_error("cannot connect to " + host_port + ": " + why);
  return ControlClient(fd);
}

ControlClient::~ControlClient() {
  if (fd_ >= 0) close(fd_);
}

ControlClient::ControlClient(ControlClient&& o) noexcept
    : fd_(std::exchange(o.fd_, -1)), eof_(o.eof_), buf_(std::move(o.buf_)), scan_(o.scan_), next_id_(o.next_id_) {}

ControlClient& ControlClient::operator=(ControlClient&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) close(fd_);
    fd_ = std::exchange(o.fd_, -1);
    eof_ = o.eof_;
    buf_ = std::move(o.buf_);
    scan_ = o.scan_;
    next_id_ = o.next_id_;
  }
  return *this;
}

void ControlClient::send_raw(std::string_view bytes) {
  while (!bytes.empty()) {
    ssize_t n = send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("the control connection is closed: ") + std::strerror(errno));
    }
    bytes.remove_prefix(static_cast<size_t>(n));
  }
}

void ControlClient::send_line(std::string_view line) {
  std::string s(line);
  s += '\n';
  send_raw(s);
}

std::optional<std::string> ControlClient::read_line(int timeout_ms) {
  using clock = std::chrono::steady_clock;
  auto deadline = clock::now() + std::chrono::milliseconds(timeout_ms);
  for (;;) {
    if (auto nl = buf_.find('\n', scan_); nl != std::string::npos) {
      std::string line = buf_.substr(0, nl);
      buf_.erase(0, nl + 1);
      scan_ = 0;
      return line;
    }
    scan_ = buf_.size();
    if (eof_) return std::nullopt;
    int wait = -1;
    if (timeout_ms >= 0) {
      auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - clock::now()).count();
      if (left <= 0) return std::nullopt;
      wait = static_cast<int>(left);
    }
    pollfd p{fd_, POLLIN, 0};
    int rc = poll(&p, 1, wait);
    if (rc < 0 && errno == EINTR) return std::nullopt;  // a signal: let the caller look at its flags
    if (rc <= 0) continue;
    char chunk[65536];
    ssize_t n = recv(fd_, chunk, sizeof chunk, 0);
    if (n <= 0) {
      if (n < 0 && errno == EINTR) continue;
      eof_ = true;
      continue;
    }
    buf_.append(chunk, static_cast<size_t>(n));
  }
}

json ControlClient::request(const std::string& op, const json& args, int timeout_ms,
                            const std::function<void(const json&)>& on_event) {
  int64_t id = next_id_++;
  send_line(json{{"id", id}, {"op", op}, {"args", args}}.dump());
  for (;;) {
    auto line = read_line(timeout_ms);
    if (!line) throw std::runtime_error(eof_ ? "the server closed the connection" : "no reply to " + op + " in time");
    json m = json::parse(*line, nullptr, false);
    if (m.is_discarded()) throw std::runtime_error("the server sent a line that is not JSON: " + line->substr(0, 200));
    if (m.contains("event")) {
      if (on_event) on_event(m);
      continue;
    }
    if (m.value("id", json()) == json(id)) return m;
  }
}

// ---- positional words ----

namespace {

json word_value(const std::string& w) {
  json v = json::parse(w, nullptr, false);
  return v.is_discarded() ? json(w) : v;
}

struct Positional {
  std::vector<const char*> names;  // in order; a trailing "*name" takes every remaining word
  size_t required;
};

const std::map<std::string, Positional, std::less<>>& positional_table() {
  // Words named by value_word() are JSON when they parse; the others are strings.
  static const std::map<std::string, Positional, std::less<>> table = {
      {"hello", {{}, 0}},
      {"types.list", {{"type"}, 0}},
      {"graph.get", {{}, 0}},
      {"graph.apply", {{"path"}, 1}},
      {"tx", {{"edits"}, 1}},
      {"node.add", {{"id", "type", "params"}, 2}},
      {"node.remove", {{"id"}, 1}},
      {"node.describe", {{"node"}, 1}},
      {"node.lifecycle", {{"node", "state"}, 2}},
      {"edge.connect", {{"from", "to"}, 2}},
      {"edge.disconnect", {{"from", "to"}, 2}},
      {"param.get", {{"node", "param"}, 1}},
      {"param.set", {{"node", "param", "value"}, 3}},
      {"events.subscribe", {{"*patterns"}, 0}},
      {"events.unsubscribe", {{"subscription"}, 1}},
      {"stats.get", {{}, 0}},
      {"stats.reset", {{}, 0}},
      {"engine.pause", {{}, 0}},
      {"engine.resume", {{}, 0}},
      {"engine.step", {{"waves"}, 0}},
      {"engine.estop", {{"reason"}, 0}},
  };
  return table;
}

bool value_word(const char* name) {
  std::string_view n(name);
  return n == "value" || n == "params" || n == "edits" || n == "waves" || n == "subscription";
}

std::string usage_of(const std::string& op, const Positional& p) {
  std::string u = op;
  for (size_t i = 0; i < p.names.size(); ++i) {
    std::string n = p.names[i][0] == '*' ? std::string(p.names[i] + 1) + "..." : p.names[i];
    u += i < p.required ? " " + n : " [" + n + "]";
  }
  return u;
}

}  // namespace

json args_from_words(const std::string& op, const std::vector<std::string>& words) {
  json args = json::object();
  auto it = positional_table().find(op);
  if (it == positional_table().end()) {
    if (!words.empty())
      throw std::invalid_argument(op + " takes no positional words; pass its args with --json '{...}'");
    return args;
  }
  const Positional& p = it->second;
  for (size_t i = 0; i < p.names.size(); ++i) {
    const char* name = p.names[i];
    if (name[0] == '*') {
      json rest = json::array();
      for (size_t k = i; k < words.size(); ++k) rest.push_back(words[k]);
      if (!rest.empty()) args[name + 1] = rest;
      return args;
    }
    if (i >= words.size()) break;
    args[name] = value_word(name) ? word_value(words[i]) : json(words[i]);
  }
  if (words.size() < p.required || words.size() > p.names.size())
    throw std::invalid_argument("usage: fovea ctl " + usage_of(op, p));
  return args;
}

std::vector<std::string> positional_usage() {
  std::vector<std::string> out;
  for (const auto& [op, p] : positional_table()) out.push_back(usage_of(op, p));
  return out;
}

}  // namespace fovea::control
