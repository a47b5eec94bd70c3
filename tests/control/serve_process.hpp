#pragma once
// A `fovea serve` child process for the control tests: started with posix_spawn (no shell),
// its stdout read until it says where it listens, ended with SIGTERM. Plus a one-shot runner
// that feeds stdin (for `fovea ctl -`). Waits are on pipes and sockets with timeouts, never sleeps.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <unistd.h>
#include <sys/wait.h>

#include <cerrno>
#include <chrono>
#include <map>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "tests/cli/run_process.hpp"

namespace fovea::test {

inline std::vector<std::string> environment_with(const std::map<std::string, std::string>& extra) {
  std::vector<std::string> env;
  for (char** e = environ; *e; ++e) {
    std::string kv(*e);
    if (!extra.count(kv.substr(0, kv.find('=')))) env.push_back(kv);
  }
  for (const auto& [k, v] : extra) env.push_back(k + "=" + v);
  return env;
}

inline pid_t spawn(const std::vector<std::string>& argv, const std::vector<std::string>& env, int in_fd, int out_fd,
                   int err_fd) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_adddup2(&fa, in_fd, 0);
  posix_spawn_file_actions_adddup2(&fa, out_fd, 1);
  posix_spawn_file_actions_adddup2(&fa, err_fd, 2);
  std::vector<char*> args, envp;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  for (const auto& e : env) envp.push_back(const_cast<char*>(e.c_str()));
  envp.push_back(nullptr);
  pid_t pid = 0;
  int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), envp.data());
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0]);
  return pid;
}

inline int wait_exit(pid_t pid) {
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + WTERMSIG(status);
}

class ServeProcess {
 public:
  // Starts `fovea serve ARGS...` and waits (up to `timeout`) for its "listening on" lines.
  explicit ServeProcess(const std::vector<std::string>& args, const std::map<std::string, std::string>& env = {},
                        std::chrono::seconds timeout = std::chrono::seconds(60)) {
    int out[2];
    if (pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe failed");
    out_fd_ = out[0];
    int devnull = open("/dev/null", O_RDONLY | O_CLOEXEC);
    std::vector<std::string> argv{fovea_bin(), "serve"};
    argv.insert(argv.end(), args.begin(), args.end());
    // stderr joins stdout so a failure to start shows in the test's message.
    pid_ = spawn(argv, environment_with(env), devnull, out[1], out[1]);
    close(out[1]);
    close(devnull);
    auto deadline = std::chrono::steady_clock::now() + timeout;
    while (unix_path_.empty() || (wants_tcp(args) && tcp_.empty())) {
      if (!read_some(deadline)) break;
      parse_listening();
    }
  }
  ~ServeProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      wait_exit(pid_);
    }
    if (out_fd_ >= 0) close(out_fd_);
  }
  ServeProcess(const ServeProcess&) = delete;
  ServeProcess& operator=(const ServeProcess&) = delete;

  const std::string& unix_path() const { return unix_path_; }
  const std::string& tcp() const { return tcp_; }
  const std::string& output() const { return output_; }
  bool started() const { return !unix_path_.empty(); }

  // SIGTERM, then the exit code (128 + signal when it died of one). Reads the rest of its output.
  int terminate(std::chrono::seconds timeout = std::chrono::seconds(60)) {
    kill(pid_, SIGTERM);
    auto deadline = std::chrono::steady_clock::now() + timeout;
    while (read_some(deadline)) {
    }
    int code = wait_exit(pid_);
    pid_ = -1;
    return code;
  }

 private:
  static bool wants_tcp(const std::vector<std::string>& args) {
    for (const auto& a : args)
      if (a == "--tcp") return true;
    return false;
  }
  // Appends what the child writes; false at end of stream or past the deadline.
  bool read_some(std::chrono::steady_clock::time_point deadline) {
    auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{out_fd_, POLLIN, 0};
    int rc = poll(&p, 1, static_cast<int>(left.count()));
    if (rc < 0 && errno == EINTR) return true;
    if (rc <= 0) return false;
    char buf[4096];
    ssize_t n = read(out_fd_, buf, sizeof buf);
    if (n <= 0) return false;
    output_.append(buf, static_cast<size_t>(n));
    return true;
  }
  void parse_listening() {
    for (const auto& [prefix, target] :
         {std::pair{"listening on unix:", &unix_path_}, std::pair{"listening on tcp:", &tcp_}}) {
      auto at = output_.find(prefix);
      if (at == std::string::npos || !target->empty()) continue;
      auto start = at + std::string(prefix).size();
      auto end = output_.find('\n', start);
      if (end != std::string::npos) *target = output_.substr(start, end - start);
    }
  }

  pid_t pid_ = -1;
  int out_fd_ = -1;
  std::string output_, unix_path_, tcp_;
};

// Runs `fovea ARGS...` with `input` on its stdin; stdout and stderr separately.
inline ProcessResult run_fovea_with_stdin(const std::vector<std::string>& args, const std::string& input) {
  signal(SIGPIPE, SIG_IGN);  // a child that exits before reading all of its input
  int in[2], out[2], err[2];
  if (pipe2(in, O_CLOEXEC) != 0 || pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0)
    throw std::runtime_error("pipe failed");
  std::vector<std::string> argv{fovea_bin()};
  argv.insert(argv.end(), args.begin(), args.end());
  pid_t pid = spawn(argv, environment_with({}), in[0], out[1], err[1]);
  close(in[0]);
  close(out[1]);
  close(err[1]);
  // A writer thread, so a child that answers before reading all its input never deadlocks us.
  std::thread writer([fd = in[1], &input] {
    size_t off = 0;
    while (off < input.size()) {
      ssize_t n = write(fd, input.data() + off, input.size() - off);
      if (n <= 0) break;
      off += static_cast<size_t>(n);
    }
    close(fd);
  });
  ProcessResult r;
  std::vector<pollfd> fds{{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
  int open_fds = 2;
  char buf[65536];
  while (open_fds > 0) {
    if (poll(fds.data(), fds.size(), 120'000) <= 0) break;
    for (size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        (i == 0 ? r.out : r.err).append(buf, static_cast<size_t>(n));
      } else {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  for (auto& f : fds)
    if (f.fd >= 0) close(f.fd);
  writer.join();
  r.exit_code = wait_exit(pid);
  return r;
}

}  // namespace fovea::test
