#pragma once
// The control socket's transport (DESIGN §8): a Unix socket (default: a fresh directory of mode
// 0700 holding a socket of mode 0600) and optionally TCP on a loopback address, whose sessions
// need the token on `hello`. One thread runs a poll loop over every listener and client:
// per-client line framing with the request size limit, replies buffered and written without
// blocking, events drained from each client's bounded queue (the engine only enqueues), and a
// client that vanishes, even mid-request, closed and unsubscribed.

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "engine/control_protocol.hpp"
#include "engine/control_session.hpp"

namespace fovea::control {

struct SocketOptions {
  size_t max_request = kDefaultMaxRequest;  // bytes per request line
  size_t max_clients = 64;
  // Reply and event bytes a client may leave unread before the server stops reading its
  // requests (replies are never dropped) and stops draining its events (they drop, counted).
  size_t max_output = size_t{8} << 20;
};

// "127.0.0.1:PORT", "[::1]:PORT" or "localhost:PORT" (PORT 0: any free port).
struct TcpEndpoint {
  std::string host;  // numeric
  int port = 0;
};
// Throws std::invalid_argument with a sentence for a malformed endpoint or a host that is not a
// loopback address (TCP carries no encryption: Fovea listens on the machine itself only).
TcpEndpoint parse_tcp_endpoint(const std::string& text);

class ControlSocket {
 public:
  explicit ControlSocket(LineService& service, SocketOptions options = {});
  ~ControlSocket();  // closes every client, removes the socket file and the directory it made
  ControlSocket(const ControlSocket&) = delete;
  ControlSocket& operator=(const ControlSocket&) = delete;

  // Listens on a Unix socket and returns its path. Empty `path`: `control.sock` in a new
  // directory `fovea-<pid>` of mode 0700 under $XDG_RUNTIME_DIR (else /tmp). A missing parent
  // directory of an explicit path is made with mode 0700. The socket's mode is 0600. A stale
  // socket file is replaced; a live one is an error. Throws std::runtime_error.
  std::filesystem::path listen_unix(const std::filesystem::path& path = {});
  // Listens on a loopback TCP address; every session from it must say hello with the token.
  // Returns "HOST:PORT" as bound. Throws std::invalid_argument (not loopback) or runtime_error.
  std::string listen_tcp(const std::string& endpoint);

  void run();   // serves until stop()
  void stop();  // from any thread (not from a signal handler)
  size_t clients() const { return clients_count_.load(); }

 private:
  struct Client;
  void accept_clients(int listener, bool tcp);
  void read_client(Client& c);
  void write_client(Client& c);
  void pump_events(Client& c);
  void drop_client(Client& c);
  void wake();

  LineService& service_;
  SocketOptions options_;
  int wake_fd_ = -1;
  struct Listener {
    int fd;
    bool tcp;
  };
  std::vector<Listener> listeners_;
  std::vector<std::unique_ptr<Client>> clients_;
  std::atomic<size_t> clients_count_{0};
  std::atomic<bool> stop_{false};
  std::filesystem::path socket_path_, made_dir_;
};

}  // namespace fovea::control
