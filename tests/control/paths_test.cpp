// Allowed roots for file paths in control requests (DESIGN §8): relative paths resolve against
// the served graph's directory; `..`, symlinks and absolute paths that lead outside are forbidden.
#include <gtest/gtest.h>

#include <fstream>

#include "engine/control_paths.hpp"
#include "engine/control_protocol.hpp"
#include "tests/cli/temp_dir.hpp"

namespace fovea::control {
namespace {

namespace fs = std::filesystem;

class ControlPaths : public ::testing::Test {
 protected:
  void SetUp() override {
    fs::create_directories(tmp.path() / "graphs" / "behaviours");
    fs::create_directories(tmp.path() / "data");
    fs::create_directories(tmp.path() / "secret");
    std::ofstream(tmp.path() / "graphs" / "track.json") << "{}";
    std::ofstream(tmp.path() / "secret" / "key") << "x";
    fs::create_symlink(tmp.path() / "secret", tmp.path() / "graphs" / "link_out");
    fs::create_symlink(tmp.path() / "graphs" / "track.json", tmp.path() / "secret" / "link_in.json");
    roots = AllowedRoots(tmp.path() / "graphs");
  }
  std::string code_of(const std::string& p) {
    try {
      (void)roots.resolve(p, "/args/path");
    } catch (const ControlError& e) {
      EXPECT_EQ(e.path, "/args/path");
      return to_string(e.code);
    }
    return "ok";
  }
  test::TempDir tmp{"fovea-paths"};
  AllowedRoots roots;
};

TEST_F(ControlPaths, RelativePathsResolveAgainstTheBase) {
  fs::path r = roots.resolve("track.json", "/args/path");
  EXPECT_EQ(r, fs::canonical(tmp.path() / "graphs" / "track.json"));
  EXPECT_EQ(code_of("behaviours/../track.json"), "ok");
  EXPECT_EQ(code_of("behaviours/not-yet-there.json"), "ok");  // the runtime says not_found
  EXPECT_EQ(code_of((tmp.path() / "graphs" / "track.json").string()), "ok");
}

TEST_F(ControlPaths, EscapesAreForbidden) {
  EXPECT_EQ(code_of("../secret/key"), "forbidden");
  EXPECT_EQ(code_of("behaviours/../../secret/key"), "forbidden");
  EXPECT_EQ(code_of("/etc/passwd"), "forbidden");
  EXPECT_EQ(code_of("link_out/key"), "forbidden");  // a symlink inside that leads out
  // `..` is taken after the symlink, as the kernel does: this names graphs/track.json itself.
  EXPECT_EQ(code_of("link_out/../graphs/track.json"), "ok");
  EXPECT_EQ(code_of("link_out/../secret/key"), "forbidden");
  EXPECT_EQ(code_of("../graphs-sibling/x.json"), "forbidden");  // a prefix of the name is not a parent
  EXPECT_EQ(code_of(""), "bad_request");
}

TEST_F(ControlPaths, AllowDirsAddRoots) {
  EXPECT_EQ(code_of("../data/x.json"), "forbidden");
  roots.add(tmp.path() / "data");
  EXPECT_EQ(code_of("../data/x.json"), "ok");
  EXPECT_EQ(roots.roots().size(), 2u);
  roots.add(tmp.path() / "data" / ".");  // the same root, not twice
  EXPECT_EQ(roots.roots().size(), 2u);
  // A symlink from outside into a root resolves to the root: allowed.
  roots.add(tmp.path() / "secret");
  EXPECT_EQ(code_of((tmp.path() / "secret" / "link_in.json").string()), "ok");
}

}  // namespace
}  // namespace fovea::control
