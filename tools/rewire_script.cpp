#include "tools/rewire_script.hpp"

#include <sstream>

#include "engine/control_server.hpp"
#include "engine/graph.hpp"
#include "engine/runtime.hpp"

namespace fovea::cli {

namespace fs = std::filesystem;

std::optional<RewireScript> RewireScript::load(const fs::path& file, Diagnostics& errors) {
  std::ifstream in(file);
  if (!in) {
    errors.push_back({file.string(), "", "cannot read the rewire script"});
    return std::nullopt;
  }
  RewireScript s;
  size_t before = errors.size();
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    json j;
    std::vector<JsonError> jerr;
    if (!parse_json_strict(line, j, jerr)) {
      for (const auto& e : jerr) errors.push_back({file.string(), e.pointer, e.message, line_no, e.column});
      continue;
    }
    auto bad = [&](const std::string& ptr, const std::string& why) { errors.push_back({file.string(), ptr, why, line_no, 1}); };
    if (!j.is_object()) {
      bad("", "each line must be a control request object with an \"at\" wave number");
      continue;
    }
    if (!j.contains("at") || !j["at"].is_number_unsigned()) {
      bad("/at", "\"at\" must be the number of waves completed before the request runs (an integer >= 0)");
      continue;
    }
    RewireStep step;
    step.at = j["at"].get<int64_t>();
    step.line = line_no;
    j.erase("at");
    if (!j.contains("id")) j["id"] = line_no;
    if (!j.contains("op") || !j["op"].is_string()) {
      bad("/op", "missing \"op\" (a control operation, docs/control-protocol.md)");
      continue;
    }
    if (!s.steps.empty() && step.at < s.steps.back().at) {
      bad("/at", "\"at\" " + std::to_string(step.at) + " comes after " + std::to_string(s.steps.back().at) +
                     ": steps run in file order, so waves must not decrease");
      continue;
    }
    step.request = std::move(j);
    s.steps.push_back(std::move(step));
  }
  if (errors.size() != before) return std::nullopt;
  return s;
}

RewireRunner::RewireRunner(const RewireScript& script, Runtime& rt, const Registry& registry, const fs::path& case_dir,
                           const fs::path& replies)
    : script_(script), replies_(replies) {
  control::ServerOptions o;
  o.base_dir = fs::absolute(case_dir);
  // The script is part of the case, trusted like its graph: its paths may point anywhere the
  // graph's may (test data next to the case), so the whole file system is an allowed root.
  o.allow_dirs = {fs::path("/")};
  server_ = std::make_unique<control::ControlServer>(rt, registry, o);
  session_ = server_->open_session("rewire-script", false, {});
  rt.on_boundary([this](int64_t waves) { at_boundary(waves); });
}

RewireRunner::~RewireRunner() {
  if (server_ && session_) server_->close_session(*session_);
}

void RewireRunner::at_boundary(int64_t waves) {
  while (next_ < script_.steps.size() && script_.steps[next_].at <= waves) {
    const RewireStep& step = script_.steps[next_++];
    json reply = server_->handle(step.request, *session_);
    replies_ << json({{"at", step.at}, {"op", step.request["op"]}, {"reply", reply}}).dump() << "\n";
  }
  replies_.flush();
}

bool RewireRunner::finish() {
  if (next_ >= script_.steps.size()) return true;
  problem_ = "rewire.jsonl line " + std::to_string(script_.steps[next_].line) + " never ran: the graph ended after " +
             "fewer than " + std::to_string(script_.steps[next_].at) + " waves";
  return false;
}

}  // namespace fovea::cli
