#pragma once
// The control operations (DESIGN §8; docs/control-protocol.md) dispatched onto a running Runtime.
// Transport-free: the socket server feeds it lines, a benchmark or test can call handle() in
// process. Single-edit ops (node.add, edge.connect, param.set, ...) are one-edit transactions with
// the edit shapes of engine/transaction.hpp.
//
// Thread-safety: handle() may be called from several threads; the Runtime serialises
// transactions. A Session belongs to one client and is used by one thread at a time.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "engine/control_paths.hpp"
#include "engine/control_protocol.hpp"
#include "engine/control_session.hpp"
#include "engine/transaction.hpp"

namespace fovea {
class Runtime;
class Registry;
}  // namespace fovea

namespace fovea::control {

struct ServerOptions {
  std::filesystem::path base_dir;                 // the served graph's directory
  std::vector<std::filesystem::path> allow_dirs;  // --allow-dir
  std::string token;                              // checked on `hello` by sessions that need one (TCP)
  size_t event_queue = kDefaultEventQueue;        // events per client before the oldest is dropped
  size_t max_subscriptions = 64;                  // per client
};

class ControlServer final : public LineService {
 public:
  ControlServer(Runtime& runtime, const Registry& registry, ServerOptions options);
  ~ControlServer();
  ControlServer(const ControlServer&) = delete;
  ControlServer& operator=(const ControlServer&) = delete;

  // A client's session. `wake` is called from an engine thread, never blocking, when the
  // session's event queue goes from empty to not empty.
  std::unique_ptr<Session> open_session(std::string peer, bool needs_token, std::function<void()> wake = {}) override;
  // Ends every subscription of the session; its queue takes no more events.
  void close_session(Session& s) override;

  // One request object → its reply object. Never throws.
  json handle(const json& request, Session& s);
  json handle(const Request& request, Session& s);
  // One request line → the reply line (with '\n'). Never throws.
  std::string handle_line(std::string_view line, Session& s) override;

  const AllowedRoots& roots() const { return roots_; }
  std::vector<std::string> ops() const;  // sorted names

  // Operations of a layer above the engine (the skill server's skill.*, the sequencer's
  // agenda.*): the handler returns the result or throws ControlError. Add them before the first
  // session opens; a name the engine already serves is a std::logic_error.
  using Op = std::function<json(const Args&, Session&)>;
  void add_op(const std::string& name, Op op);

 private:
  void add_ops();
  json dispatch(const Request& r, Session& s);
  json transact_one(json edit, const Args& a, const std::string& pointer);
  json run_tx(std::vector<Edit> edits, bool dry_run, const std::string& edits_pointer, bool single);

  Runtime& rt_;
  const Registry& registry_;
  ServerOptions options_;
  AllowedRoots roots_;
  std::map<std::string, Op, std::less<>> ops_;
};

}  // namespace fovea::control
