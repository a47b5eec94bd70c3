#include "engine/control_server.hpp"

#include <algorithm>
#include <exception>

#include "engine/graph.hpp"
#include "engine/registry.hpp"
#include "engine/runtime.hpp"

namespace fovea::control {

namespace {

json diagnostics_json(const Diagnostics& d) {
  json out = json::array();
  for (const auto& e : d) {
    json j = {{"pointer", e.pointer}, {"message", e.message}};
    if (!e.file.empty()) j["file"] = e.file;
    if (e.line > 0) j["line"] = e.line, j["column"] = e.column;
    out.push_back(std::move(j));
  }
  return out;
}

// Request args → an edit object of engine/transaction.hpp, keeping only the edit's own keys.
json edit_from_args(const char* op, const json& args, std::initializer_list<const char*> keys) {
  json e = {{"op", op}};
  for (const char* k : keys)
    if (args.contains(k)) e[k] = args.at(k);
  return e;
}

}  // namespace

ControlServer::ControlServer(Runtime& runtime, const Registry& registry, ServerOptions options)
    : rt_(runtime), registry_(registry), options_(std::move(options)), roots_(options_.base_dir) {
  for (const auto& d : options_.allow_dirs) roots_.add(d);
  add_ops();
}

ControlServer::~ControlServer() = default;

std::unique_ptr<Session> ControlServer::open_session(std::string peer, bool needs_token, std::function<void()> wake) {
  auto s = std::make_unique<Session>();
  s->peer = std::move(peer);
  s->needs_token = needs_token;
  s->events = std::make_shared<EventQueue>(options_.event_queue, std::move(wake));
  return s;
}

void ControlServer::close_session(Session& s) {
  for (int id : s.subscriptions) rt_.bus().unsubscribe(id);
  s.subscriptions.clear();
  // A publish already under way may still call a handler it copied: the handler holds the queue
  // by shared_ptr, and a closed queue ignores it.
  if (s.events) s.events->close();
}

void ControlServer::add_op(const std::string& name, Op op) {
  if (!ops_.emplace(name, std::move(op)).second) throw std::logic_error("control op \"" + name + "\" exists already");
}

std::vector<std::string> ControlServer::ops() const {
  std::vector<std::string> names;
  for (const auto& [name, op] : ops_) names.push_back(name);
  return names;
}

std::string ControlServer::handle_line(std::string_view line, Session& s) {
  ParseResult p = parse_request(line);
  if (!p.request) return encode_line(error_reply(p.id, *p.error));
  return encode_line(handle(*p.request, s));
}

json ControlServer::handle(const json& request, Session& s) {
  ParseResult p = request_from_json(request);
  if (!p.request) return error_reply(p.id, *p.error);
  return handle(*p.request, s);
}

json ControlServer::handle(const Request& r, Session& s) {
  try {
    return ok_reply(r.id, dispatch(r, s));
  } catch (const ControlError& e) {
    return error_reply(r.id, e);
  } catch (const ConfigError& e) {
    return error_reply(r.id, Code::invalid_graph, e.what());
  } catch (const std::exception& e) {
    return error_reply(r.id, Code::internal, std::string("internal error: ") + e.what());
  } catch (...) {
    return error_reply(r.id, Code::internal, "internal error");
  }
}

json ControlServer::dispatch(const Request& r, Session& s) {
  auto op = ops_.find(r.op);
  if (op == ops_.end()) {
    std::string hint;
    if (auto dot = r.op.find('.'); dot != std::string::npos) {
      std::string group = r.op.substr(0, dot + 1);
      for (const auto& [name, fn] : ops_)
        if (name.rfind(group, 0) == 0) hint += (hint.empty() ? "" : ", ") + name;
    }
    throw ControlError(
        Code::unknown_op,
        "unknown op \"" + r.op + "\"" + (hint.empty() ? " (hello lists the ops)" : " (did you mean " + hint + "?)"),
        "/op");
  }
  if (s.needs_token && !s.authenticated && r.op != "hello")
    throw ControlError(Code::unauthorized,
                       "say hello with the token first: {\"op\": \"hello\", \"args\": {\"token\": ...}}");
  return op->second(Args(r.args), s);
}

json ControlServer::run_tx(std::vector<Edit> edits, bool dry_run, const std::string& edits_pointer, bool single) {
  // Where edit i sits in the request: /args/edits/i for tx, /args itself for a single-edit op.
  auto edit_pointer = [&](size_t i) { return single ? edits_pointer : edits_pointer + "/" + std::to_string(i); };
  // The runtime's pointers name edits as /edits/i/...: make them point into the request.
  auto request_pointer = [&](const std::string& p) {
    if (p.rfind("/edits/", 0) != 0) return p;
    size_t end = p.find('/', 7);
    std::string index = p.substr(7, end == std::string::npos ? std::string::npos : end - 7);
    if (index.empty() || index.find_first_not_of("0123456789") != std::string::npos) return p;
    return edit_pointer(std::stoul(index)) + (end == std::string::npos ? "" : p.substr(end));
  };
  TxOptions o;
  o.dry_run = dry_run;
  o.base_dir = roots_.base();
  o.allowed_roots = roots_.roots();
  // A file an edit names must lie inside the roots; the runtime checks the files it reads on
  // from there (includes, path parameters) against the same roots.
  for (size_t i = 0; i < edits.size(); ++i) {
    if (edits[i].op != Edit::Op::apply || edits[i].path.empty()) continue;
    std::string where = edit_pointer(i) + "/path";
    std::filesystem::path file = roots_.resolve(edits[i].path, where);
    std::error_code ec;
    if (!std::filesystem::is_regular_file(file, ec))
      throw ControlError(Code::not_found, "no graph file " + file.string(), where);
    edits[i].path = file.string();
  }
  TxResult tx = rt_.transact(edits, o);
  if (tx.ok) return tx.to_json();
  for (auto& d : tx.errors) d.pointer = request_pointer(d.pointer);
  std::string path, message = tx.message();
  if (!tx.errors.empty()) {
    path = tx.errors.front().pointer;
    message = tx.errors.front().message;
    if (!single && tx.failed_edit >= 0 && static_cast<size_t>(tx.failed_edit) < edits.size())
      message = "edit " + std::to_string(tx.failed_edit) + " (" + to_string(edits[tx.failed_edit].op) + "): " + message;
  }
  if (path.empty() && tx.failed_edit >= 0) path = edit_pointer(static_cast<size_t>(tx.failed_edit));
  ControlError e(code_from_string(tx.code), message, path);
  e.detail = {{"failed_edit", tx.failed_edit}, {"dry_run", dry_run}, {"errors", diagnostics_json(tx.errors)}};
  throw e;
}

json ControlServer::transact_one(json edit, const Args& a, const std::string& pointer) {
  Diagnostics errors;
  auto e = parse_edit(edit, pointer, errors);
  if (!e) {
    const Diagnostic& d = errors.front();
    ControlError err(Code::bad_request, d.message, d.pointer);
    err.detail = {{"errors", diagnostics_json(errors)}};
    throw err;
  }
  std::vector<Edit> edits{std::move(*e)};
  return run_tx(std::move(edits), a.flag("dry_run"), pointer, true);
}

void ControlServer::add_ops() {
  ops_["hello"] = [this](const Args& a, Session& s) {
    a.only({"token", "client"});
    (void)a.opt_string("client");
    auto token = a.opt_string("token");
    // A session that needs the token gets it checked on every hello that carries one; a
    // second hello without one keeps the session as it is.
    if (s.needs_token && (token || !s.authenticated)) {
      s.authenticated = false;
      if (!token)
        throw ControlError(Code::unauthorized, "this connection needs the token: hello with args.token", "/args/token");
      // Constant-time comparison: the reply time must not tell how much of a guess was right.
      const std::string& want = options_.token;
      unsigned diff = token->size() == want.size() ? 0u : 1u;
      for (size_t i = 0; i < token->size(); ++i)
        diff |= static_cast<unsigned char>((*token)[i]) ^
                static_cast<unsigned char>(want[i % std::max<size_t>(want.size(), 1)]);
      if (diff != 0 || want.empty()) throw ControlError(Code::unauthorized, "wrong token", "/args/token");
      s.authenticated = true;
    }
    return json{{"protocol", kProtocolVersion},
                {"engine", FOVEA_VERSION},
                {"graph_format", kGraphFormatVersion},
                {"epoch", rt_.epoch()},
                {"ops", ops()}};
  };
  ops_["types.list"] = [this](const Args& a, Session&) {
    a.only({"type"});
    auto type = a.opt_string("type");
    if (!type) return registry_.to_json();
    const NodeSpec* spec = registry_.find(*type);
    if (!spec)
      throw ControlError(Code::not_found, "no node type \"" + *type + "\" (types.list lists them)", "/args/type");
    return spec->to_json();
  };
  ops_["graph.get"] = [this](const Args& a, Session&) {
    a.only({});
    return json{{"epoch", rt_.epoch()}, {"graph", rt_.graph_json()}};
  };
  ops_["graph.apply"] = [this](const Args& a, Session&) {
    a.only({"graph", "path", "args", "dry_run"});
    if (a.has("graph") == a.has("path"))
      throw ControlError(Code::bad_request, "graph.apply takes either \"graph\" (an inline graph) or \"path\" (a file)",
                         "/args");
    return transact_one(edit_from_args("apply", a.raw(), {"graph", "path", "args"}), a, "/args");
  };
  ops_["tx"] = [this](const Args& a, Session&) {
    a.only({"edits", "dry_run"});
    const json& list = a.array("edits");
    if (list.empty()) throw ControlError(Code::bad_request, "\"edits\" is empty", "/args/edits");
    Diagnostics errors;
    auto edits = parse_edits(list, "/args/edits", errors);
    if (!edits) {
      ControlError err(Code::bad_request, errors.empty() ? "bad edits" : errors.front().message,
                       errors.empty() ? "/args/edits" : errors.front().pointer);
      err.detail = {{"errors", diagnostics_json(errors)}};
      throw err;
    }
    return run_tx(std::move(*edits), a.flag("dry_run"), "/args/edits", false);
  };
  ops_["node.add"] = [this](const Args& a, Session&) {
    a.only({"id", "type", "params", "dry_run"});
    return transact_one(edit_from_args("add_node", a.raw(), {"id", "type", "params"}), a, "/args");
  };
  ops_["node.remove"] = [this](const Args& a, Session&) {
    a.only({"id", "dry_run"});
    return transact_one(edit_from_args("remove_node", a.raw(), {"id"}), a, "/args");
  };
  ops_["node.lifecycle"] = [this](const Args& a, Session&) {
    a.only({"node", "state", "dry_run"});
    return transact_one(edit_from_args("set_lifecycle", a.raw(), {"node", "state"}), a, "/args");
  };
  ops_["edge.connect"] = [this](const Args& a, Session&) {
    a.only({"from", "to", "dry_run"});
    return transact_one(edit_from_args("connect", a.raw(), {"from", "to"}), a, "/args");
  };
  ops_["edge.disconnect"] = [this](const Args& a, Session&) {
    a.only({"from", "to", "dry_run"});
    return transact_one(edit_from_args("disconnect", a.raw(), {"from", "to"}), a, "/args");
  };
  ops_["param.set"] = [this](const Args& a, Session&) {
    a.only({"node", "param", "value", "dry_run"});
    (void)a.value("value");
    return transact_one(edit_from_args("set_param", a.raw(), {"node", "param", "value"}), a, "/args");
  };
  ops_["node.describe"] = [this](const Args& a, Session&) {
    a.only({"node"});
    std::string node = a.string("node");
    auto d = rt_.describe(node);
    if (!d) throw ControlError(Code::not_found, "no node \"" + node + "\" in the running graph", "/args/node");
    return *d;
  };
  ops_["param.get"] = [this](const Args& a, Session&) {
    a.only({"node", "param"});
    std::string node = a.string("node");
    auto param = a.opt_string("param");
    if (!param) {
      GraphSpec g = rt_.graph();
      auto n = g.nodes.find(node);
      if (n == g.nodes.end())
        throw ControlError(Code::not_found, "no node \"" + node + "\" in the running graph", "/args/node");
      return json{{"node", node}, {"params", n->second.params}};
    }
    auto v = rt_.param(node, *param);
    if (!v) {
      if (!rt_.describe(node))
        throw ControlError(Code::not_found, "no node \"" + node + "\" in the running graph", "/args/node");
      throw ControlError(Code::not_found, "node \"" + node + "\" has no parameter \"" + *param + "\"", "/args/param");
    }
    return json{{"node", node}, {"param", *param}, {"value", *v}};
  };
  ops_["events.subscribe"] = [this](const Args& a, Session& s) {
    a.only({"patterns", "nodes"});
    std::vector<std::string> patterns = a.strings("patterns"), nodes = a.strings("nodes");
    if (s.subscriptions.size() >= options_.max_subscriptions)
      throw ControlError(Code::conflict, "this connection already has " + std::to_string(s.subscriptions.size()) +
                                             " subscriptions; unsubscribe one first");
    std::shared_ptr<EventQueue> queue = s.events;
    int id = rt_.bus().subscribe(patterns, nodes, [queue](const Event& e) { queue->push(e); });
    s.subscriptions.push_back(id);
    return json{{"subscription", id}, {"patterns", patterns}, {"nodes", nodes}, {"queue", queue->capacity()}};
  };
  ops_["events.unsubscribe"] = [this](const Args& a, Session& s) {
    a.only({"subscription"});
    int id = static_cast<int>(a.integer("subscription", -1, 0, 1 << 30));
    auto it = std::find(s.subscriptions.begin(), s.subscriptions.end(), id);
    if (it == s.subscriptions.end())
      throw ControlError(Code::not_found, "this connection has no subscription " + std::to_string(id),
                         "/args/subscription");
    rt_.bus().unsubscribe(id);
    s.subscriptions.erase(it);
    return json{{"subscription", id}, {"dropped", s.events->dropped_total()}};
  };
  ops_["stats.get"] = [this](const Args& a, Session& s) {
    a.only({});
    json nodes = json::array();
    for (const auto& n : rt_.stats()) nodes.push_back(n.to_json());
    return json{{"epoch", rt_.epoch()},
                {"waves", rt_.waves_completed()},
                {"drops", rt_.drops()},
                {"paused", rt_.paused()},
                {"estopped", rt_.estopped()},
                {"nodes", std::move(nodes)},
                {"events_dropped", s.events->dropped_total()}};
  };
  ops_["stats.reset"] = [this](const Args& a, Session&) {
    a.only({});
    rt_.reset_stats();
    return json::object();
  };
  ops_["engine.pause"] = [this](const Args& a, Session&) {
    a.only({});
    rt_.pause();
    return json{{"paused", true}, {"waves", rt_.waves_completed()}};
  };
  ops_["engine.resume"] = [this](const Args& a, Session&) {
    a.only({});
    rt_.resume();
    return json{{"paused", false}};
  };
  ops_["engine.step"] = [this](const Args& a, Session&) {
    a.only({"waves"});
    int waves = static_cast<int>(a.integer("waves", 1, 1, 1'000'000));
    if (!rt_.paused()) throw ControlError(Code::conflict, "engine.step needs a paused engine (engine.pause first)");
    rt_.step(waves);
    return json{{"stepped", waves}};
  };
  ops_["engine.estop"] = [this](const Args& a, Session&) {
    a.only({"reason", "release"});
    if (a.flag("release")) {
      rt_.release_estop();
    } else {
      auto reason = a.opt_string("reason");
      rt_.estop(reason ? *reason : "control request");
    }
    return json{{"estopped", rt_.estopped()}};
  };
}

}  // namespace fovea::control
