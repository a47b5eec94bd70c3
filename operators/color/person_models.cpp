#include "operators/color/person_models.hpp"

#include <map>
#include <mutex>

namespace fovea::ops {

namespace {

struct Store {
  std::mutex mu;
  std::map<std::string, json> models;
  int issued = 0;
};

Store& store() {
  static Store s;
  return s;
}

}  // namespace

std::string PersonModels::put(const std::string& id, json model) {
  Store& s = store();
  std::lock_guard lock(s.mu);
  std::string key = id == "new" ? "person-" + std::to_string(++s.issued) : id;
  s.models[key] = std::move(model);
  return key;
}

std::optional<json> PersonModels::get(const std::string& id) {
  Store& s = store();
  std::lock_guard lock(s.mu);
  auto it = s.models.find(id);
  if (it == s.models.end()) return std::nullopt;
  return it->second;
}

void PersonModels::clear() {
  Store& s = store();
  std::lock_guard lock(s.mu);
  s.models.clear();
  s.issued = 0;
}

}  // namespace fovea::ops
