#pragma once
// The sequencer's knowledge base (DESIGN §10): ground facts plus frames with single inheritance,
// a tell / ask interface with pattern variables, retraction, change subscriptions and consistent
// snapshots for export (the planner operator turns a snapshot into a STRIPS problem).
//
// Facts are ground lists, `(on box-a box-b)`. A frame is a named thing with a parent and slots; a
// slot set on a frame is seen by every descendant that does not set it itself (override). Frames
// answer ask as derived facts: `(isa F A)` for every ancestor A of F, and `(S F V)` for every
// slot S that F has or inherits with value V. So one pattern language covers both:
// `(isa ?o ball)`, `(color ?o red)`, `(object ball ?id red ?d)`.
//
// Everything is single-threaded and deterministic: ask returns explicit facts in the order they
// were told, then frame facts in name order; a snapshot is sorted by text. Subscribers see every
// change of the derived facts too, including those of descendants when an inherited slot changes.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sequencer/term.hpp"

namespace fovea::seq {

struct KbChange {
  enum class Kind { told, retracted };
  Kind kind = Kind::told;
  SExpr fact;
  uint64_t revision = 0;  // the knowledge base's revision after the change
};

// Every fact at one revision, sorted by text: what the planner operator exports.
struct KbSnapshot {
  uint64_t revision = 0;
  std::vector<SExpr> facts;
  std::string str() const;  // one fact per line
};

// A misuse: a fact with variables, an unknown parent frame, an inheritance cycle.
class KbError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class KnowledgeBase {
 public:
  using Subscriber = std::function<void(const KbChange&)>;

  // ---- frames ----
  // Creates `name` under `parent` ("" for a root), or moves an existing frame to a new parent
  // (its own slots stay). Throws KbError for an unknown parent or a cycle.
  void define_frame(const std::string& name, const std::string& parent = "");
  // Removes a frame and its own slots; its children move to its parent.
  bool remove_frame(const std::string& name);
  bool has_frame(const std::string& name) const { return frames_.count(name) != 0; }
  std::optional<std::string> parent(const std::string& frame) const;
  bool isa(const std::string& frame, const std::string& ancestor) const;
  void set_slot(const std::string& frame, const std::string& slot, SExpr value);  // throws for an unknown frame
  bool remove_slot(const std::string& frame, const std::string& slot);
  // The slot's value as `frame` sees it: its own or the nearest ancestor's.
  std::optional<SExpr> slot(const std::string& frame, const std::string& slot) const;

  // ---- facts ----
  // Adds a ground fact; false when it was already there. Throws KbError for a non-ground fact.
  bool tell(const SExpr& fact);
  // Removes every explicit fact that `pattern` matches; returns how many.
  size_t retract(const SExpr& pattern);
  // Every way `pattern` matches a fact or a frame fact, extending `given`.
  std::vector<Bindings> ask(const SExpr& pattern, const Bindings& given = {}) const;
  // A conjunction; `(not P)` holds when P has no match under the bindings so far; `(= A B)` and
  // `(!= A B)` compare A and B after substituting the bindings so far.
  std::vector<Bindings> ask_all(const std::vector<SExpr>& patterns, const Bindings& given = {}) const;
  bool holds(const std::vector<SExpr>& patterns, const Bindings& given = {}) const {
    return !ask_all(patterns, given).empty();
  }

  // ---- changes ----
  // Calls `fn` for every change whose fact `pattern` matches; returns an id for unsubscribe.
  int subscribe(SExpr pattern, Subscriber fn);
  void unsubscribe(int id);
  uint64_t revision() const { return revision_; }
  KbSnapshot snapshot() const;

 private:
  struct Frame {
    std::string parent;
    std::map<std::string, SExpr> slots;
  };
  struct Subscription {
    int id;
    SExpr pattern;
    Subscriber fn;
  };

  std::vector<SExpr> frame_facts(const std::string& frame) const;
  std::vector<std::string> subtree(const std::string& frame) const;  // frame and its descendants
  std::vector<SExpr> facts_of(const std::vector<std::string>& frames) const;
  // Notifies the difference between two fact lists, as one revision.
  void publish_difference(const std::vector<SExpr>& before, const std::vector<SExpr>& after);
  void publish(KbChange::Kind kind, const SExpr& fact);

  std::vector<SExpr> facts_;
  std::map<std::string, Frame> frames_;
  std::vector<Subscription> subscriptions_;
  int next_subscription_ = 1;
  uint64_t revision_ = 0;
};

}  // namespace fovea::seq
