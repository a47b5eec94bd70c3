// Edits: their JSON shape (DESIGN §8) and how a list of them turns one graph into the next, each
// edit checked against the state the earlier ones produced (DESIGN §6).
#include "engine/transaction.hpp"

#include <set>

#include "engine/edit_apply.hpp"
#include "engine/params.hpp"

namespace fovea {

namespace {

constexpr const char* kOpNames[] = {"add_node", "remove_node", "connect", "disconnect", "set_param", "set_lifecycle", "apply"};

std::optional<PortRef> parse_port(const json& j, const std::string& ptr, Diagnostics& errors) {
  if (!j.is_string()) {
    errors.push_back({"", ptr, "must be a string \"node.port\""});
    return std::nullopt;
  }
  auto s = j.get<std::string>();
  auto dot = s.find('.');
  if (dot == std::string::npos || dot == 0 || dot + 1 == s.size()) {
    errors.push_back({"", ptr, "\"" + s + "\" is not \"node.port\""});
    return std::nullopt;
  }
  return PortRef{s.substr(0, dot), s.substr(dot + 1)};
}

}  // namespace

const char* to_string(Edit::Op op) { return kOpNames[static_cast<int>(op)]; }

json to_json(const Edit& e) {
  json j = {{"op", to_string(e.op)}};
  switch (e.op) {
    case Edit::Op::add_node: j["id"] = e.id, j["type"] = e.type, j["params"] = e.params; break;
    case Edit::Op::remove_node: j["id"] = e.id; break;
    case Edit::Op::connect:
    case Edit::Op::disconnect: j["from"] = e.from.str(), j["to"] = e.to.str(); break;
    case Edit::Op::set_param: j["node"] = e.id, j["param"] = e.param, j["value"] = e.value; break;
    case Edit::Op::set_lifecycle: j["node"] = e.id, j["state"] = e.state; break;
    case Edit::Op::apply:
      if (e.spec) j["graph"] = e.spec->to_json();
      else if (!e.path.empty()) j["path"] = e.path;
      else j["graph"] = e.graph;
      if (!e.args.empty()) j["args"] = e.args;
      break;
  }
  return j;
}

std::optional<Edit> parse_edit(const json& j, const std::string& pointer, Diagnostics& errors) {
  if (!j.is_object()) {
    errors.push_back({"", pointer, "an edit must be an object with an \"op\""});
    return std::nullopt;
  }
  size_t before = errors.size();
  auto op_it = j.find("op");
  if (op_it == j.end() || !op_it->is_string()) {
    errors.push_back({"", pointer + "/op", "missing \"op\" (one of add_node, remove_node, connect, disconnect, set_param, set_lifecycle, apply)"});
    return std::nullopt;
  }
  std::string op = op_it->get<std::string>();
  Edit e;
  bool known = false;
  for (int i = 0; i < 7; ++i)
    if (op == kOpNames[i]) e.op = static_cast<Edit::Op>(i), known = true;
  if (!known) {
    std::vector<std::string> names(std::begin(kOpNames), std::end(kOpNames));
    errors.push_back({"", pointer + "/op", "unknown edit \"" + op + "\"" + did_you_mean(op, names)});
    return std::nullopt;
  }
  std::set<std::string> allowed{"op"};
  auto str = [&](const char* key, std::string& out) {
    allowed.insert(key);
    auto it = j.find(key);
    if (it == j.end()) errors.push_back({"", pointer, op + " needs \"" + key + "\""});
    else if (!it->is_string() || it->get<std::string>().empty())
      errors.push_back({"", pointer + "/" + key, "\"" + std::string(key) + "\" must be a non-empty string"});
    else out = it->get<std::string>();
  };
  auto port = [&](const char* key, PortRef& out) {
    allowed.insert(key);
    auto it = j.find(key);
    if (it == j.end()) errors.push_back({"", pointer, op + " needs \"" + key + "\": \"node.port\""});
    else if (auto p = parse_port(*it, pointer + "/" + key, errors)) out = *p;
  };
  switch (e.op) {
    case Edit::Op::add_node: {
      str("id", e.id);
      str("type", e.type);
      allowed.insert("params");
      if (j.contains("params")) {
        if (!j["params"].is_object()) errors.push_back({"", pointer + "/params", "\"params\" must be an object"});
        else e.params = j["params"];
      }
      if (e.id.find('.') != std::string::npos)
        errors.push_back({"", pointer + "/id", "node id \"" + e.id + "\" must contain no '.' (edges name ports as node.port)"});
      break;
    }
    case Edit::Op::remove_node: str("id", e.id); break;
    case Edit::Op::connect:
    case Edit::Op::disconnect:
      port("from", e.from);
      port("to", e.to);
      break;
    case Edit::Op::set_param:
      str("node", e.id);
      str("param", e.param);
      allowed.insert("value");
      if (!j.contains("value")) errors.push_back({"", pointer, "set_param needs \"value\""});
      else e.value = j["value"];
      break;
    case Edit::Op::set_lifecycle:
      str("node", e.id);
      if (!e.id.empty() || j.contains("state")) str("state", e.state);
      if (!e.state.empty() && e.state != "active" && e.state != "inactive" && e.state != "reset")
        errors.push_back({"", pointer + "/state", "state \"" + e.state + "\" is not one of active, inactive, reset"});
      break;
    case Edit::Op::apply: {
      allowed.insert("graph");
      allowed.insert("path");
      allowed.insert("args");
      if (j.contains("args")) {
        if (!j["args"].is_object()) errors.push_back({"", pointer + "/args", "\"args\" must be an object of placeholder values"});
        else e.args = j["args"];
      }
      bool g = j.contains("graph"), p = j.contains("path");
      if (g == p) errors.push_back({"", pointer, "apply needs exactly one of \"graph\" (an inline graph) or \"path\""});
      else if (g && !j["graph"].is_object()) errors.push_back({"", pointer + "/graph", "\"graph\" must be an object"});
      else if (g) e.graph = j["graph"];
      else str("path", e.path);
      break;
    }
  }
  for (const auto& [k, v] : j.items())
    if (!allowed.contains(k)) errors.push_back({"", pointer + "/" + pointer_escape(k), "unknown key \"" + k + "\" in " + op});
  if (errors.size() != before) return std::nullopt;
  return e;
}

std::optional<std::vector<Edit>> parse_edits(const json& j, const std::string& pointer, Diagnostics& errors) {
  if (!j.is_array()) {
    errors.push_back({"", pointer, "edits must be an array"});
    return std::nullopt;
  }
  std::vector<Edit> out;
  size_t before = errors.size();
  for (size_t i = 0; i < j.size(); ++i)
    if (auto e = parse_edit(j[i], pointer + "/" + std::to_string(i), errors)) out.push_back(std::move(*e));
  if (errors.size() != before) return std::nullopt;
  return out;
}

std::string TxResult::message() const {
  if (ok) return dry_run ? "dry run: the transaction is valid" : "committed epoch " + std::to_string(epoch);
  std::string s = failed_edit >= 0 ? "edit " + std::to_string(failed_edit) + " failed" : "transaction failed";
  if (!errors.empty()) s += ": " + (errors[0].pointer.empty() ? "" : errors[0].pointer + ": ") + errors[0].message;
  if (errors.size() > 1) s += " (and " + std::to_string(errors.size() - 1) + " more)";
  return s;
}

json TxResult::to_json() const {
  if (ok) return {{"ok", true}, {"dry_run", dry_run}, {"epoch", epoch}, {"diff", diff}};
  json errs = json::array();
  for (const auto& d : errors) {
    json e = {{"message", d.message}};
    if (!d.pointer.empty()) e["path"] = d.pointer;
    if (!d.file.empty()) e["file"] = d.file;
    if (d.line) e["line"] = d.line, e["column"] = d.column;
    errs.push_back(e);
  }
  json j = {{"ok", false}, {"code", code}, {"message", message()}, {"errors", errs}, {"epoch", epoch}};
  if (failed_edit >= 0) j["failed_edit"] = failed_edit;
  return j;
}

}  // namespace fovea
