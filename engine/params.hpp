#pragma once
// Parameter checking against a NodeSpec: every parameter known, of its type, in range, defaults
// filled in, path parameters resolved against the declaring file's directory.

#include <filesystem>
#include <functional>

#include "engine/diagnostic.hpp"
#include "engine/spec.hpp"

namespace fovea {

// Checks one parameter value; returns an empty string when it is valid, else the sentence.
std::string check_param_value(const ParamSpec& p, const json& value);

// Where a parameter value was written: messages point there, relative paths resolve there.
struct ParamOrigin {
  std::string file, pointer;
  std::filesystem::path base_dir;
};
using ParamOriginFn = std::function<ParamOrigin(const std::string& key)>;

// `given` is the node's "params" object; `origin_of` says where each value was written (an
// including file may override an included one's values). A missing required parameter is
// reported at `node_file`/`node_pointer`. Returns the parameters with defaults filled in and
// path parameters resolved.
json complete_params(const NodeSpec& spec, const json& given, const ParamOriginFn& origin_of,
                     const std::string& node_file, const std::string& node_pointer, Diagnostics& errors);
// All values written in one place: pointers below `pointer` (e.g. "/nodes/seg/params").
json complete_params(const NodeSpec& spec, const json& given, const std::filesystem::path& base_dir,
                     const std::string& file, const std::string& pointer, Diagnostics& errors);

// " (did you mean \"x\"?)" for the closest known word, or "".
std::string did_you_mean(const std::string& word, const std::vector<std::string>& known);

// Resolves a path parameter: "-" and absolute paths stay, others are joined to base_dir.
std::string resolve_path(const std::string& value, const std::filesystem::path& base_dir);

}  // namespace fovea
