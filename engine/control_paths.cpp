#include "engine/control_paths.hpp"

#include <algorithm>

#include "engine/control_protocol.hpp"
#include "engine/edit_apply.hpp"

namespace fovea::control {

namespace fs = std::filesystem;

namespace {

// Absolute, with symlinks of the existing prefix followed and `.`/`..` of the rest folded.
fs::path resolved(const fs::path& p) {
  std::error_code ec;
  fs::path r = fs::weakly_canonical(fs::absolute(p), ec);
  if (ec) r = fs::absolute(p).lexically_normal();
  return r;
}

}  // namespace

AllowedRoots::AllowedRoots(const fs::path& base) : base_(resolved(base)) { roots_.push_back(base_); }

void AllowedRoots::add(const fs::path& root) {
  fs::path r = resolved(root);
  if (std::find(roots_.begin(), roots_.end(), r) == roots_.end()) roots_.push_back(r);
}

// One containment rule for the control socket and for transactions (engine/edit_apply.hpp).
bool AllowedRoots::inside(const fs::path& p) const { return path_inside(p, roots_); }

fs::path AllowedRoots::resolve(const std::string& path, const std::string& where) const {
  if (path.empty()) throw ControlError(Code::bad_request, "the path is empty", where);
  if (path.find('\0') != std::string::npos) throw ControlError(Code::bad_request, "the path holds a NUL byte", where);
  fs::path p(path);
  if (p.is_relative()) p = base_ / p;
  fs::path r = resolved(p);
  if (!inside(r)) {
    std::string roots;
    for (const auto& root : roots_) roots += (roots.empty() ? "" : ", ") + root.string();
    throw ControlError(Code::forbidden,
                       "\"" + path + "\" lies outside the allowed directories (" + roots +
                           "); start fovea serve with --allow-dir to allow another",
                       where);
  }
  return r;
}

}  // namespace fovea::control
