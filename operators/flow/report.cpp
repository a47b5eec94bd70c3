#include "operators/flow/report.hpp"

namespace fovea::ops {

NodeSpec Report::spec() {
  return SpecBuilder("flow.report", "Emits an event with the identifiers of a list input (once, or on change).")
      .input(kIn, "in", InputMode::trigger, "a list (its elements' JSON form carries the identifier field)")
      .text("event", "report", "the event's name")
      .text("field", "id", "identifier field of an element; elements without it are ignored")
      .flag("once", true, "fire the first time only; off: whenever the set of identifiers changes")
      .integer("min_count", 1, 0, {}, "identifiers needed before it fires (0: an empty list fires too)")
      .integer("max_count", -1, -1, {}, "at most this many identifiers for it to fire; -1: no limit")
      .event("<event>", {"ids", "objects"}, "the identifiers (sorted) and the elements that carry them");
}

void Report::configure(const Params& p) {
  event_ = p.get<std::string>("event");
  field_ = p.get<std::string>("field");
  once_ = p.get<bool>("once");
  min_count_ = p.get<int64_t>("min_count");
  max_count_ = p.get<int64_t>("max_count");
  if (event_.empty()) throw ConfigError("event: must not be empty");
  if (max_count_ >= 0 && max_count_ < min_count_)
    throw ConfigError("max_count: " + std::to_string(max_count_) + " is below min_count " + std::to_string(min_count_) +
                      ": the report could never fire");
  fired_ = false;
  last_.clear();
}

void Report::process(Context& ctx) {
  if (once_ && fired_) return;
  const json v = ctx.packet(kIn).value_json();
  if (!v.is_array()) return;
  std::set<std::string> ids;
  json objects = json::array();
  for (const auto& e : v) {
    if (!e.is_object() || !e.contains(field_)) continue;
    ids.insert(e[field_].is_string() ? e[field_].get<std::string>() : e[field_].dump());
    objects.push_back(e);
  }
  const auto count = static_cast<int64_t>(ids.size());
  if (count < min_count_ || (max_count_ >= 0 && count > max_count_)) return;
  if (fired_ && ids == last_) return;  // unchanged since the last report
  last_ = ids;
  fired_ = true;
  ctx.emit(event_, {{"ids", json(std::vector<std::string>(ids.begin(), ids.end()))}, {"objects", objects}});
}

}  // namespace fovea::ops
