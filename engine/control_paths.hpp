#pragma once
// Where file paths in control requests may point (DESIGN §8): inside the allowed roots only — the
// served graph's directory and each `fovea serve --allow-dir`. A relative path resolves against
// the base directory (the served graph's). `..` escapes, symlinks that lead out and absolute
// paths outside every root are refused with code `forbidden`.

#include <filesystem>
#include <string>
#include <vector>

namespace fovea::control {

class AllowedRoots {
 public:
  AllowedRoots() = default;
  // `base` is where relative paths resolve; it is an allowed root too.
  explicit AllowedRoots(const std::filesystem::path& base);
  void add(const std::filesystem::path& root);  // resolved (symlinks followed) once, here

  const std::filesystem::path& base() const { return base_; }
  const std::vector<std::filesystem::path>& roots() const { return roots_; }

  // The absolute, symlink-resolved form of `path` when it lies inside a root; else throws
  // ControlError(forbidden) naming `where` (the request's JSON pointer). The file need not exist:
  // its longest existing prefix is resolved and the rest normalised.
  std::filesystem::path resolve(const std::string& path, const std::string& where) const;
  bool inside(const std::filesystem::path& resolved) const;

 private:
  std::filesystem::path base_;
  std::vector<std::filesystem::path> roots_;
};

}  // namespace fovea::control
