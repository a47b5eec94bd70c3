#pragma once
// Parameter checking against a NodeSpec: every parameter known, of its type, in range, defaults
// filled in, path parameters resolved against the declaring file's directory.

#include <filesystem>

#include "engine/diagnostic.hpp"
#include "engine/spec.hpp"

namespace fovea {

// Checks one parameter value; returns an empty string when it is valid, else the sentence.
std::string check_param_value(const ParamSpec& p, const json& value);

// `given` is the node's "params" object. Problems are appended to `errors` with pointers below
// `pointer` (e.g. "/nodes/seg/params"). Returns the completed parameters.
json complete_params(const NodeSpec& spec, const json& given, const std::filesystem::path& base_dir,
                     const std::string& file, const std::string& pointer, Diagnostics& errors);

// Resolves a path parameter: "-" and absolute paths stay, others are joined to base_dir.
std::string resolve_path(const std::string& value, const std::filesystem::path& base_dir);

}  // namespace fovea
