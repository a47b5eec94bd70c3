#pragma once
// Runs a program as a child process (posix_spawn, no shell) and captures what it writes, for tests
// of the `fovea` command line. Header-only: the CLI tests are its only users.

#include <fcntl.h>
#include <poll.h>
#include <spawn.h>
#include <unistd.h>
#include <sys/wait.h>

#include <cerrno>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

extern char** environ;  // NOLINT(readability-redundant-declaration): POSIX, not in every header

namespace fovea::test {

struct ProcessResult {
  int exit_code = -1;  // -1 when the child did not exit normally
  int signal = 0;      // the signal that ended the child, 0 when it exited
  std::string out;     // stdout, or stdout and stderr interleaved when merged
  std::string err;     // stderr when not merged
  bool exited() const { return signal == 0 && exit_code >= 0; }
};

enum class Streams { merged, separate };

// Runs argv[0] (a path; PATH is not searched) with argv, stdin from /dev/null. Throws
// std::runtime_error when the process cannot be started.
inline ProcessResult run_process(const std::vector<std::string>& argv, Streams streams = Streams::merged) {
  int out_pipe[2], err_pipe[2] = {-1, -1};
  if (pipe(out_pipe) != 0) throw std::runtime_error("pipe failed");
  if (streams == Streams::separate && pipe(err_pipe) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&fa, out_pipe[1], 1);
  posix_spawn_file_actions_adddup2(&fa, streams == Streams::merged ? out_pipe[1] : err_pipe[1], 2);
  for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]})
    if (fd >= 0) posix_spawn_file_actions_addclose(&fa, fd);
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  close(out_pipe[1]);
  if (err_pipe[1] >= 0) close(err_pipe[1]);
  if (rc != 0) {
    close(out_pipe[0]);
    if (err_pipe[0] >= 0) close(err_pipe[0]);
    throw std::runtime_error("cannot start " + argv[0] + ": " + std::to_string(rc));
  }
  ProcessResult r;
  // Read both pipes until both are closed, so a child filling one of them never blocks.
  std::vector<pollfd> fds{{out_pipe[0], POLLIN, 0}};
  if (err_pipe[0] >= 0) fds.push_back({err_pipe[0], POLLIN, 0});
  int open_fds = static_cast<int>(fds.size());
  char buf[65536];
  while (open_fds > 0) {
    if (poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (size_t i = 0; i < fds.size(); ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      ssize_t n = read(fds[i].fd, buf, sizeof buf);
      if (n > 0) {
        (i == 0 ? r.out : r.err).append(buf, static_cast<size_t>(n));
      } else if (n == 0 || errno != EINTR) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open_fds;
      }
    }
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) r.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  return r;
}

// The fovea binary under test: $FOVEA_BIN, set by ctest (tests/CMakeLists.txt).
inline std::string fovea_bin() {
  const char* b = std::getenv("FOVEA_BIN");
  return b ? b : FOVEA_BUILD_DIR "/fovea";
}

// A file of the source tree, e.g. source_path("graphs/scenarios/office.json").
inline std::string source_path(const std::string& rel) { return std::string(FOVEA_SOURCE_DIR) + "/" + rel; }

// Runs `fovea ARGS...`.
inline ProcessResult run_fovea(const std::vector<std::string>& args, Streams streams = Streams::merged) {
  std::vector<std::string> argv{fovea_bin()};
  argv.insert(argv.end(), args.begin(), args.end());
  return run_process(argv, streams);
}

}  // namespace fovea::test
