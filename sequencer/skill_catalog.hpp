#pragma once
// Skill declarations (DESIGN §9): what the sequencer may call, read from skills/<server>/*.json
// (format in docs/skills.md). The task-net loader checks every step against them — name, arity,
// event names — and the agenda interpreter uses them to tell a skill's ending events (success,
// failure) from its informational ones and to pick its result out of an event payload.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/diagnostic.hpp"
#include "sequencer/sexpr.hpp"

namespace fovea::seq {

struct SkillEvent {
  enum class Ends { none, success, failure };  // none: informational (wait-for can still wait for it)
  std::string name;                            // "object.reached"
  std::vector<std::string> payload;            // field order for wait-for patterns: (object.reached ?id)
  Ends ends = Ends::none;
  std::string doc;
  // The node event of the behaviour that is this skill event (skills/skill_server.hpp rules),
  // e.g. search.finished from flow.report's search.found; empty: the same name.
  std::string from;
};

struct SkillResult {
  std::string event;  // a success event of the skill
  std::string field;  // its payload field
  bool first = false; // take the first element of an array field (search: the first match)
};

struct SkillDecl {
  std::string name;    // the task-net name, e.g. search-object
  std::string server;  // vision, person, speech, manipulation, ... (its folder)
  std::string doc;
  std::string behaviour;  // behaviour graph file it applies, relative to the repository root
  std::optional<SExpr> command;  // the server command with the arguments as ?variables
  std::vector<std::string> arguments;
  std::vector<std::string> commands;  // lifecycle commands: configure, activate, deactivate
  std::vector<SkillEvent> events;
  std::optional<SkillResult> result;
  bool at_once = false;  // succeeds when activated (say) instead of on an ending event
  std::vector<std::string> resources;  // ptu, base, camera, arm, speaker: one owner at a time
  std::string stand_in;  // non-empty: a stand-in until the real skill exists, and why
  std::string file;

  const SkillEvent* event(const std::string& name) const;
};

class SkillCatalog {
 public:
  // Adds or replaces a declaration (tests declare skills in code).
  void add(SkillDecl decl);
  const SkillDecl* find(const std::string& name) const;
  // Every skill that declares event `name`.
  std::vector<const SkillDecl*> declaring(const std::string& event) const;
  const std::map<std::string, SkillDecl>& all() const { return skills_; }

  // Reads every <root>/<server>/*.json; problems go to `errors` with the file and JSON pointer.
  // Files are read in name order so that a duplicate is reported on the same file every time.
  static SkillCatalog load_dir(const std::filesystem::path& root, Diagnostics& errors);
  // One declaration file; nullopt (and errors) when it is invalid.
  static std::optional<SkillDecl> load_file(const std::filesystem::path& file, Diagnostics& errors);
  // The same from text (fuzzing, tests); `file` is only for messages.
  static std::optional<SkillDecl> parse(const std::string& text, const std::string& file, Diagnostics& errors);

 private:
  std::map<std::string, SkillDecl> skills_;
};

}  // namespace fovea::seq
