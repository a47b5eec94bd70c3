#pragma once
// A blocking client of the control socket: `fovea ctl`, the socket tests and benchmarks use it.
// Lines each way; replies are told from pushed events by the `event` key (DESIGN §8).

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/packet.hpp"

namespace fovea::control {

class ControlClient {
 public:
  // Throw std::runtime_error naming the address when the connection fails.
  static ControlClient connect_unix(const std::filesystem::path& path);
  static ControlClient connect_tcp(const std::string& host_port);
  ~ControlClient();
  ControlClient(ControlClient&& other) noexcept;
  ControlClient& operator=(ControlClient&& other) noexcept;

  // Writes all bytes (blocking); throws std::runtime_error when the server is gone.
  void send_raw(std::string_view bytes);
  void send_line(std::string_view line);  // adds the '\n'
  // The next line without its '\n'; nullopt after `timeout_ms` (-1: no limit) or at end of stream.
  std::optional<std::string> read_line(int timeout_ms = -1);
  bool eof() const { return eof_; }
  int fd() const { return fd_; }

  // Sends {"id", "op", "args"} and returns the reply with that id; events that arrive first go to
  // `on_event`. Throws std::runtime_error on timeout or a closed connection.
  json request(const std::string& op, const json& args = json::object(), int timeout_ms = 30'000,
               const std::function<void(const json& event)>& on_event = {});

 private:
  explicit ControlClient(int fd) : fd_(fd) {}
  int fd_ = -1;
  bool eof_ = false;
  std::string buf_;
  size_t scan_ = 0;  // bytes of buf_ known to hold no '\n'
  int64_t next_id_ = 1;
};

// `fovea ctl OP WORDS...`: the positional words of an op as its args. A value word is JSON when it
// parses, else a string (`param.set seg colors '["red"]'`, `param.set gray to gray`). Throws
// std::invalid_argument with the op's usage.
json args_from_words(const std::string& op, const std::vector<std::string>& words);
// The usage line of each op with positional words, for `fovea ctl --help`.
std::vector<std::string> positional_usage();

}  // namespace fovea::control
