// The crash-stop table: a process that dies of a fatal signal first writes every registered
// device stop (death tests run the crash in a child process).
#include <fcntl.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "hw/crash_stop.hpp"

namespace fovea::hw {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class CrashStopTest : public ::testing::TestWithParam<int> {};

TEST_P(CrashStopTest, AFatalSignalWritesEveryRegisteredStopFirst) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const int sig = GetParam();
  // Names the re-executed child computes alike (not its pid), unique per build folder.
  const std::string tag = std::to_string(std::hash<std::string>{}(FOVEA_BUILD_DIR)) + "-" + std::to_string(sig);
  fs::path a = fs::temp_directory_path() / ("fovea-crash-a-" + tag);
  fs::path b = fs::temp_directory_path() / ("fovea-crash-b-" + tag);
  if (!::testing::internal::InDeathTestChild()) {
    fs::remove(a);
    fs::remove(b);
  }
  EXPECT_DEATH(
      {
        int fa = ::open(a.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
        int fb = ::open(b.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0600);
        CrashStop base(fa, "{\"v\":0,\"w\":0,\"why\":\"crash\"}\n");
        CrashStop ptu(fb, "H ");
        CrashStop gone(fb, "never");  // unregistered before the crash
        gone = CrashStop();
        std::raise(sig);
      },
      "");
  EXPECT_EQ(slurp(a), "{\"v\":0,\"w\":0,\"why\":\"crash\"}\n");
  EXPECT_EQ(slurp(b), "H ");
  fs::remove(a);
  fs::remove(b);
}

INSTANTIATE_TEST_SUITE_P(Signals, CrashStopTest, ::testing::Values(SIGABRT, SIGSEGV, SIGFPE),
                         [](const ::testing::TestParamInfo<int>& p) {
                           return std::string(p.param == SIGABRT ? "abort" : p.param == SIGSEGV ? "segv" : "fpe");
                         });

TEST(CrashStop, RefusesWhatItCannotWriteInAHandler) {
  EXPECT_THROW(CrashStop(-1, "x"), std::invalid_argument);
  EXPECT_THROW(CrashStop(1, std::string(300, 'x')), std::invalid_argument);
}

}  // namespace
}  // namespace fovea::hw
