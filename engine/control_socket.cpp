#include "engine/control_socket.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <unistd.h>
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <stdexcept>

namespace fovea::control {

namespace fs = std::filesystem;

namespace {

std::string errno_text() { return std::strerror(errno); }

bool blank(std::string_view line) { return line.find_first_not_of(" \t\r") == std::string_view::npos; }

sockaddr_un unix_address(const fs::path& path) {
  sockaddr_un addr{};
  addr.sun_family = AF_UNIX;
  const std::string s = path.string();
  if (s.size() >= sizeof addr.sun_path)
    throw std::runtime_error("socket path " + s + " is longer than " + std::to_string(sizeof addr.sun_path - 1) +
                             " bytes, the limit of a Unix socket address");
  std::memcpy(addr.sun_path, s.c_str(), s.size() + 1);
  return addr;
}

// A directory of ours that nobody else may enter: made here, or left by an earlier process of
// the same pid and still 0700 and ours.
void make_private_dir(const fs::path& dir) {
  if (mkdir(dir.c_str(), 0700) != 0) {
    if (errno != EEXIST) throw std::runtime_error("cannot create " + dir.string() + ": " + errno_text());
    struct stat st {};
    if (lstat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode) || st.st_uid != getuid() || (st.st_mode & 077) != 0)
      throw std::runtime_error(dir.string() + " exists and is not a private directory of this user; pass --socket");
  }
  if (chmod(dir.c_str(), 0700) != 0) throw std::runtime_error("cannot chmod " + dir.string() + ": " + errno_text());
}

// A socket file already at `path`: replace it when no one listens there, refuse otherwise.
void clear_stale_socket(const fs::path& path) {
  struct stat st {};
  if (lstat(path.c_str(), &st) != 0) return;
  if (!S_ISSOCK(st.st_mode)) throw std::runtime_error(path.string() + " exists and is not a socket");
  int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  sockaddr_un addr = unix_address(path);
  bool live = fd >= 0 && connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;  // NOLINT
  if (fd >= 0) close(fd);
  if (live) throw std::runtime_error("another server listens on " + path.string());
  unlink(path.c_str());
}

bool loopback(const sockaddr* a) {
  if (a->sa_family == AF_INET) {
    const auto* in = reinterpret_cast<const sockaddr_in*>(a);  // NOLINT
    return (ntohl(in->sin_addr.s_addr) >> 24) == 127;
  }
  if (a->sa_family == AF_INET6) {
    const auto* in6 = reinterpret_cast<const sockaddr_in6*>(a);  // NOLINT
    if (IN6_IS_ADDR_LOOPBACK(&in6->sin6_addr)) return true;
    return IN6_IS_ADDR_V4MAPPED(&in6->sin6_addr) && in6->sin6_addr.s6_addr[12] == 127;
  }
  return false;
}

}  // namespace

TcpEndpoint parse_tcp_endpoint(const std::string& text) {
  auto colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 == text.size())
    throw std::invalid_argument("\"" + text + "\" is not HOST:PORT (e.g. 127.0.0.1:7700)");
  std::string host = text.substr(0, colon), port = text.substr(colon + 1);
  if (host.size() >= 2 && host.front() == '[' && host.back() == ']') host = host.substr(1, host.size() - 2);
  if (host == "localhost") host = "127.0.0.1";
  if (port.find_first_not_of("0123456789") != std::string::npos || port.size() > 5 || std::stoi(port) > 65535)
    throw std::invalid_argument("\"" + port + "\" is not a port number (0 to 65535)");
  addrinfo hints{};
  hints.ai_flags = AI_NUMERICHOST | AI_NUMERICSERV;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  if (getaddrinfo(host.c_str(), port.c_str(), &hints, &res) != 0 || !res)
    throw std::invalid_argument("\"" + host + "\" is not a numeric IP address (use 127.0.0.1 or ::1)");
  bool ok = loopback(res->ai_addr);
  freeaddrinfo(res);
  if (!ok)
    throw std::invalid_argument("refusing to listen on " + host +
                                ": the control socket carries no encryption, so TCP binds to loopback only "
                                "(127.0.0.1 or ::1); reach it from elsewhere through an SSH tunnel");
  return {host, std::stoi(port)};
}

struct ControlSocket::Client {
  int fd = -1;
  bool tcp = false;
  std::unique_ptr<Session> session;
  LineFramer framer;
  std::string out;
  size_t out_off = 0;
  bool read_closed = false;  // the peer finished sending: close once the replies are written
  bool dead = false;
  std::deque<Event> events;  // scratch for draining the queue
  size_t pending() const { return out.size() - out_off; }
};

ControlSocket::ControlSocket(LineService& service, SocketOptions options) : service_(service), options_(options) {
  wake_fd_ = eventfd(0, EFD_NONBLOCK | EFD_CLOEXEC);
  if (wake_fd_ < 0) throw std::runtime_error("eventfd: " + errno_text());
}

ControlSocket::~ControlSocket() {
  for (auto& c : clients_) drop_client(*c);
  clients_.clear();
  for (const auto& l : listeners_) close(l.fd);
  if (!socket_path_.empty()) unlink(socket_path_.c_str());
  if (!made_dir_.empty()) rmdir(made_dir_.c_str());
  close(wake_fd_);
}

fs::path ControlSocket::listen_unix(const fs::path& requested) {
  fs::path path = requested;
  if (path.empty()) {
    const char* xdg = std::getenv("XDG_RUNTIME_DIR");
    std::error_code ec;
    fs::path base = xdg && *xdg && fs::is_directory(xdg, ec) ? fs::path(xdg) : fs::path("/tmp");
    fs::path dir = base / ("fovea-" + std::to_string(getpid()));
    make_private_dir(dir);
    made_dir_ = dir;
    path = dir / "control.sock";
  } else {
    path = fs::absolute(path);
    std::error_code ec;
    if (!fs::exists(path.parent_path(), ec)) {
      make_private_dir(path.parent_path());
      made_dir_ = path.parent_path();
    }
  }
  sockaddr_un addr = unix_address(path);
  clear_stale_socket(path);
  int fd = socket(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::runtime_error("socket: " + errno_text());
  // The socket file is made 0600 from the start: no moment in which another user may connect.
  mode_t old = umask(0177);
  int rc = bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr);  // NOLINT
  int bind_errno = errno;
  umask(old);
  if (rc != 0 || chmod(path.c_str(), 0600) != 0 || listen(fd, 16) != 0) {
    std::string why = std::strerror(rc != 0 ? bind_errno : errno);
    close(fd);
    throw std::runtime_error("cannot listen on " + path.string() + ": " + why);
  }
  listeners_.push_back({fd, false});
  socket_path_ = path;
  return path;
}

std::string ControlSocket::listen_tcp(const std::string& endpoint) {
  TcpEndpoint ep = parse_tcp_endpoint(endpoint);
  addrinfo hints{};
  hints.ai_flags = AI_NUMERICHOST | AI_NUMERICSERV;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  std::string port = std::to_string(ep.port);
  if (getaddrinfo(ep.host.c_str(), port.c_str(), &hints, &res) != 0 || !res)
    throw std::invalid_argument("\"" + ep.host + "\" is not a numeric IP address");
  int fd = socket(res->ai_family, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    freeaddrinfo(res);
    throw std::runtime_error("socket: " + errno_text());
  }
  int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  int rc = bind(fd, res->ai_addr, res->ai_addrlen);
  freeaddrinfo(res);
  if (rc != 0 || listen(fd, 16) != 0) {
    std::string why = errno_text();
    close(fd);
    throw std::runtime_error("cannot listen on " + endpoint + ": " + why);
  }
  sockaddr_storage bound{};
  socklen_t len = sizeof bound;
  getsockname(fd, reinterpret_cast<sockaddr*>(&bound), &len);                                               // NOLINT
  int bound_port = bound.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&bound)->sin6_port)  // NOLINT
                                               : ntohs(reinterpret_cast<sockaddr_in*>(&bound)->sin_port);   // NOLINT
  listeners_.push_back({fd, true});
  bool v6 = ep.host.find(':') != std::string::npos;
  return (v6 ? "[" + ep.host + "]" : ep.host) + ":" + std::to_string(bound_port);
}

void ControlSocket::wake() {
  uint64_t one = 1;
  // Non-blocking; a full counter (2^64 - 2 wakes unread) already means "wake up".
  [[maybe_unused]] ssize_t n = write(wake_fd_, &one, sizeof one);
}

void ControlSocket::stop() {
  stop_ = true;
  wake();
}

void ControlSocket::run() {
  std::vector<pollfd> fds;
  std::vector<Client*> polled;
  while (!stop_) {
    fds.clear();
    polled.clear();
    fds.push_back({wake_fd_, POLLIN, 0});
    for (const auto& l : listeners_) fds.push_back({l.fd, POLLIN, 0});
    for (auto& c : clients_) {
      short ev = 0;
      // Back-pressure: a client that does not read its replies is not read from either.
      if (!c->read_closed && c->pending() < options_.max_output) ev |= POLLIN;
      if (c->pending() > 0) ev |= POLLOUT;
      fds.push_back({c->fd, ev, 0});
      polled.push_back(c.get());
    }
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("poll: " + errno_text());
    }
    if (fds[0].revents & POLLIN) {
      uint64_t n = 0;
      [[maybe_unused]] ssize_t r = read(wake_fd_, &n, sizeof n);
    }
    if (stop_) break;
    for (size_t i = 0; i < listeners_.size(); ++i)
      if (fds[1 + i].revents & POLLIN) accept_clients(listeners_[i].fd, listeners_[i].tcp);
    size_t first_client = 1 + listeners_.size();
    for (size_t i = 0; i < polled.size(); ++i) {
      Client& c = *polled[i];
      short re = fds[first_client + i].revents;
      if (re & (POLLIN | POLLHUP | POLLERR)) read_client(c);
    }
    for (auto& c : clients_) {
      if (c->dead) continue;
      pump_events(*c);
      if (c->pending() > 0) write_client(*c);
      if (c->read_closed && c->pending() == 0) c->dead = true;
    }
    for (auto it = clients_.begin(); it != clients_.end();) {
      if ((*it)->dead) {
        drop_client(**it);
        it = clients_.erase(it);
      } else {
        ++it;
      }
    }
    clients_count_ = clients_.size();
  }
}

void ControlSocket::accept_clients(int listener, bool tcp) {
  for (;;) {
    int fd = accept4(listener, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;  // EAGAIN, or a connection that died in the backlog
    if (clients_.size() >= options_.max_clients) {
      std::string line = encode_line(
          error_reply(nullptr, Code::conflict, "too many clients (" + std::to_string(options_.max_clients) + ")"));
      [[maybe_unused]] ssize_t n = send(fd, line.data(), line.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      close(fd);
      continue;
    }
    auto c = std::make_unique<Client>();
    c->fd = fd;
    c->tcp = tcp;
    c->framer = LineFramer(options_.max_request);
    c->session = service_.open_session(tcp ? "tcp" : "unix", tcp, [this] { wake(); });
    clients_.push_back(std::move(c));
  }
}

void ControlSocket::read_client(Client& c) {
  if (c.dead || c.read_closed) return;
  char buf[65536];
  ssize_t n = recv(c.fd, buf, sizeof buf, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) return;
    c.dead = true;  // reset by the peer
    return;
  }
  LineFramer::Handlers h{
      [&](std::string_view line) {
        if (blank(line)) return;
        c.out += service_.handle_line(line, *c.session);
        pump_events(c);  // events a request caused go out before the next request's reply
      },
      [&] {
        c.out += encode_line(error_reply(nullptr, Code::too_large,
                                         "the request line is longer than " + std::to_string(options_.max_request) +
                                             " bytes; the rest of it is skipped"));
      }};
  if (n == 0) {
    c.framer.finish(h);
    c.read_closed = true;
    return;
  }
  c.framer.feed(std::string_view(buf, static_cast<size_t>(n)), h);
}

void ControlSocket::write_client(Client& c) {
  while (c.pending() > 0) {
    ssize_t n = send(c.fd, c.out.data() + c.out_off, c.pending(), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) c.dead = true;  // EPIPE: the client is gone
      break;
    }
    c.out_off += static_cast<size_t>(n);
  }
  if (c.out_off == c.out.size()) {
    c.out.clear();
    c.out_off = 0;
  } else if (c.out_off > (size_t{1} << 20)) {
    c.out.erase(0, c.out_off);
    c.out_off = 0;
  }
}

void ControlSocket::pump_events(Client& c) {
  if (c.pending() >= options_.max_output) return;  // they wait in the bounded queue, and drop there
  int64_t dropped = c.session->events->take(c.events);
  if (dropped > 0) {
    Event notice;
    notice.name = "events.dropped";
    notice.payload = {{"dropped", dropped}, {"total", c.session->events->dropped_total()}};
    c.out += encode_line(event_message(notice));
  }
  for (const Event& e : c.events) c.out += encode_line(event_message(e));
  c.events.clear();
}

void ControlSocket::drop_client(Client& c) {
  if (c.session) service_.close_session(*c.session);
  if (c.fd >= 0) close(c.fd);
  c.fd = -1;
}

}  // namespace fovea::control
