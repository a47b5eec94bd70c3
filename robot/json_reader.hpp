#pragma once
// Reads the robot description and scenario files: typed fields with defaults and ranges, every
// problem collected as a Diagnostic with the file and the JSON pointer (DESIGN §4: errors name
// where), never an exception or a silent default.

#include <array>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "engine/diagnostic.hpp"
#include "engine/packet.hpp"

namespace fovea {

class JsonReader {
 public:
  JsonReader(std::string file, Diagnostics& errors) : file_(std::move(file)), errors_(&errors) {}

  // Parses a whole file strictly (duplicate keys are errors, syntax errors carry line/column).
  static bool parse_file(const std::filesystem::path& path, json& out, Diagnostics& errors);

  void error(const std::string& pointer, const std::string& message) const;
  const std::string& file() const { return file_; }

  // `obj` must be an object; reports keys not in `known` (a typo is an error, not a silent default).
  bool object(const json& obj, const std::string& ptr, std::initializer_list<const char*> known) const;
  bool object(const json& obj, const std::string& ptr, std::span<const char* const> known) const;
  double number(const json& obj, const std::string& ptr, const char* key, std::optional<double> def,
                std::optional<double> min = {}, std::optional<double> max = {}) const;
  int integer(const json& obj, const std::string& ptr, const char* key, std::optional<int> def, int min, int max) const;
  bool boolean(const json& obj, const std::string& ptr, const char* key, bool def) const;
  std::string string(const json& obj, const std::string& ptr, const char* key, std::optional<std::string> def) const;
  // A fixed-length array of numbers, e.g. a position [x, y].
  template <size_t N>
  std::array<double, N> numbers(const json& obj, const std::string& ptr, const char* key,
                                std::optional<std::array<double, N>> def) const {
    std::array<double, N> out = def.value_or(std::array<double, N>{});
    const json* v = field(obj, ptr, key, def.has_value());
    if (!v) return out;
    if (!v->is_array() || v->size() != N) {
      error(ptr + "/" + key, "must be an array of " + std::to_string(N) + " numbers");
      return out;
    }
    for (size_t i = 0; i < N; ++i) {
      if (!(*v)[i].is_number()) {
        error(ptr + "/" + key + "/" + std::to_string(i), "must be a number");
        continue;
      }
      out[i] = (*v)[i].get<double>();
    }
    return out;
  }
  // The member `key`, or nullptr when absent (an error when required).
  const json* field(const json& obj, const std::string& ptr, const char* key, bool optional) const;

 private:
  std::string file_;
  Diagnostics* errors_;
};

}  // namespace fovea
