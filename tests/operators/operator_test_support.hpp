#pragma once
// Shared by the operator tests: the registry of built-in operators, a scratch folder per test and
// the repository's test data.

#include <atomic>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "operators/register.hpp"
#include "tests/support/harness.hpp"

namespace fovea::testing {

inline const Registry& builtin_registry() {
  static const Registry registry = [] {
    Registry r;
    register_builtin_operators(r);
    return r;
  }();
  return registry;
}

// tests/data/<name> in the source tree.
inline std::filesystem::path test_data(const std::string& name) {
  return std::filesystem::path(FOVEA_SOURCE_DIR) / "tests" / "data" / name;
}

// A new empty folder under gtest's temp dir, named after the running test and unique per
// process; removed with its contents when the test ends.
class ScratchDir {
 public:
  ScratchDir() {
    static std::atomic<int> counter{0};
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = "fovea-";
    if (info) name += std::string(info->test_suite_name()) + "-" + info->name() + "-";
    name += std::to_string(::getpid()) + "-" + std::to_string(counter++);
    path_ = std::filesystem::path(::testing::TempDir()) / name;
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;

  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

}  // namespace fovea::testing
