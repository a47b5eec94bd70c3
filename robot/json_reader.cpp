#include "robot/json_reader.hpp"

#include <fstream>
#include <sstream>

#include "engine/graph.hpp"

namespace fovea {

bool JsonReader::parse_file(const std::filesystem::path& path, json& out, Diagnostics& errors) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    errors.push_back({path.string(), "", "cannot open the file"});
    return false;
  }
  std::stringstream ss;
  ss << in.rdbuf();
  std::vector<JsonError> json_errors;
  if (parse_json_strict(ss.str(), out, json_errors)) return true;
  for (const auto& e : json_errors) errors.push_back({path.string(), e.pointer, e.message, e.line, e.column});
  return false;
}

void JsonReader::error(const std::string& pointer, const std::string& message) const {
  errors_->push_back({file_, pointer, message});
}

bool JsonReader::object(const json& obj, const std::string& ptr, std::initializer_list<const char*> known) const {
  return object(obj, ptr, std::span<const char* const>(known.begin(), known.size()));
}

bool JsonReader::object(const json& obj, const std::string& ptr, std::span<const char* const> known) const {
  if (!obj.is_object()) {
    error(ptr, "must be an object");
    return false;
  }
  for (const auto& [key, value] : obj.items()) {
    bool found = false;
    for (const char* k : known) found = found || key == k;
    if (!found) {
      std::string list;
      for (const char* k : known) list += std::string(list.empty() ? "" : ", ") + k;
      error(ptr + "/" + pointer_escape(key), "unknown key \"" + key + "\" (expected one of " + list + ")");
    }
  }
  return true;
}

const json* JsonReader::field(const json& obj, const std::string& ptr, const char* key, bool optional) const {
  if (obj.is_object()) {
    auto it = obj.find(key);
    if (it != obj.end()) return &*it;
  }
  if (!optional) error(ptr + "/" + key, "is required");
  return nullptr;
}

double JsonReader::number(const json& obj, const std::string& ptr, const char* key, std::optional<double> def,
                          std::optional<double> min, std::optional<double> max) const {
  const json* v = field(obj, ptr, key, def.has_value());
  if (!v) return def.value_or(0);
  if (!v->is_number()) {
    error(ptr + "/" + key, "must be a number");
    return def.value_or(0);
  }
  double d = v->get<double>();
  if ((min && d < *min) || (max && d > *max)) {
    std::ostringstream msg;
    msg << d << " is out of range [" << (min ? std::to_string(*min) : "-inf") << ", "
        << (max ? std::to_string(*max) : "inf") << "]";
    error(ptr + "/" + key, msg.str());
  }
  return d;
}

int JsonReader::integer(const json& obj, const std::string& ptr, const char* key, std::optional<int> def, int min,
                        int max) const {
  const json* v = field(obj, ptr, key, def.has_value());
  if (!v) return def.value_or(0);
  if (!v->is_number_integer()) {
    error(ptr + "/" + key, "must be an integer");
    return def.value_or(0);
  }
  auto i = v->get<int64_t>();
  if (i < min || i > max) {
    error(ptr + "/" + key,
          std::to_string(i) + " is out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]");
    return def.value_or(min);
  }
  return static_cast<int>(i);
}

bool JsonReader::boolean(const json& obj, const std::string& ptr, const char* key, bool def) const {
  const json* v = field(obj, ptr, key, true);
  if (!v) return def;
  if (!v->is_boolean()) {
    error(ptr + "/" + key, "must be true or false");
    return def;
  }
  return v->get<bool>();
}

std::string JsonReader::string(const json& obj, const std::string& ptr, const char* key,
                               std::optional<std::string> def) const {
  const json* v = field(obj, ptr, key, def.has_value());
  if (!v) return def.value_or("");
  if (!v->is_string()) {
    error(ptr + "/" + key, "must be a string");
    return def.value_or("");
  }
  return v->get<std::string>();
}

}  // namespace fovea
