#include "sequencer/kb.hpp"

#include <algorithm>

namespace fovea::seq {

namespace {

bool contains(const std::vector<SExpr>& facts, const SExpr& f) {
  return std::any_of(facts.begin(), facts.end(), [&](const SExpr& g) { return same_term(f, g); });
}

}  // namespace

std::string KbSnapshot::str() const {
  std::string out;
  for (const SExpr& f : facts) out += f.str() + "\n";
  return out;
}

// ---- frames ----

void KnowledgeBase::define_frame(const std::string& name, const std::string& parent) {
  if (name.empty()) throw KbError("a frame needs a name");
  if (!parent.empty()) {
    if (!frames_.count(parent)) throw KbError("frame '" + name + "': unknown parent frame '" + parent + "'");
    if (parent == name || isa(parent, name))
      throw KbError("frame '" + name + "': parent '" + parent + "' would make an inheritance cycle");
  }
  const std::vector<std::string> affected = frames_.count(name) ? subtree(name) : std::vector<std::string>{name};
  const std::vector<SExpr> before = facts_of(affected);
  frames_[name].parent = parent;
  publish_difference(before, facts_of(affected));
}

bool KnowledgeBase::remove_frame(const std::string& name) {
  auto it = frames_.find(name);
  if (it == frames_.end()) return false;
  const std::vector<std::string> affected = subtree(name);
  const std::vector<SExpr> before = facts_of(affected);
  const std::string grandparent = it->second.parent;
  for (auto& [n, f] : frames_)
    if (f.parent == name) f.parent = grandparent;
  frames_.erase(it);
  publish_difference(before, facts_of(affected));
  return true;
}

std::optional<std::string> KnowledgeBase::parent(const std::string& frame) const {
  auto it = frames_.find(frame);
  if (it == frames_.end() || it->second.parent.empty()) return std::nullopt;
  return it->second.parent;
}

bool KnowledgeBase::isa(const std::string& frame, const std::string& ancestor) const {
  // Bounded by the number of frames: define_frame refuses cycles, this guards anyway.
  std::string at = frame;
  for (size_t hops = 0; hops <= frames_.size(); ++hops) {
    auto it = frames_.find(at);
    if (it == frames_.end() || it->second.parent.empty()) return false;
    if (it->second.parent == ancestor) return true;
    at = it->second.parent;
  }
  return false;
}

void KnowledgeBase::set_slot(const std::string& frame, const std::string& slot_name, SExpr value) {
  auto it = frames_.find(frame);
  if (it == frames_.end()) throw KbError("set slot '" + slot_name + "': unknown frame '" + frame + "'");
  if (auto v = unbound_variable(value, {})) throw KbError("slot values are ground; " + *v + " is a variable");
  const std::vector<std::string> affected = subtree(frame);
  const std::vector<SExpr> before = facts_of(affected);
  it->second.slots[slot_name] = std::move(value);
  publish_difference(before, facts_of(affected));
}

bool KnowledgeBase::remove_slot(const std::string& frame, const std::string& slot_name) {
  auto it = frames_.find(frame);
  if (it == frames_.end() || !it->second.slots.count(slot_name)) return false;
  const std::vector<std::string> affected = subtree(frame);
  const std::vector<SExpr> before = facts_of(affected);
  it->second.slots.erase(slot_name);
  publish_difference(before, facts_of(affected));
  return true;
}

std::optional<SExpr> KnowledgeBase::slot(const std::string& frame, const std::string& slot_name) const {
  std::string at = frame;
  for (size_t hops = 0; hops <= frames_.size() && !at.empty(); ++hops) {
    auto it = frames_.find(at);
    if (it == frames_.end()) return std::nullopt;
    if (auto s = it->second.slots.find(slot_name); s != it->second.slots.end()) return s->second;
    at = it->second.parent;
  }
  return std::nullopt;
}

std::vector<SExpr> KnowledgeBase::frame_facts(const std::string& frame) const {
  std::vector<SExpr> out;
  std::map<std::string, SExpr> seen;  // nearest definition of each slot wins (override)
  std::string at = frame;
  for (size_t hops = 0; hops <= frames_.size() && !at.empty(); ++hops) {
    auto it = frames_.find(at);
    if (it == frames_.end()) break;
    if (at != frame) out.push_back(list({symbol("isa"), symbol(frame), symbol(at)}));
    for (const auto& [name, value] : it->second.slots) seen.emplace(name, value);
    at = it->second.parent;
  }
  for (const auto& [name, value] : seen) out.push_back(list({symbol(name), symbol(frame), value}));
  return out;
}

std::vector<std::string> KnowledgeBase::subtree(const std::string& frame) const {
  std::vector<std::string> out;
  for (const auto& [name, f] : frames_)
    if (name == frame || isa(name, frame)) out.push_back(name);
  return out;
}

std::vector<SExpr> KnowledgeBase::facts_of(const std::vector<std::string>& frames) const {
  std::vector<SExpr> out;
  for (const std::string& f : frames) {
    std::vector<SExpr> some = frame_facts(f);
    out.insert(out.end(), some.begin(), some.end());
  }
  return out;
}

// ---- facts ----

bool KnowledgeBase::tell(const SExpr& fact) {
  if (auto v = unbound_variable(fact, {})) throw KbError("tell " + fact.str() + ": facts are ground; " + *v + " is a variable");
  if (!fact.is_list() || fact.items.empty()) throw KbError("tell " + fact.str() + ": a fact is a non-empty list");
  if (contains(facts_, fact)) return false;
  facts_.push_back(fact);
  ++revision_;
  publish(KbChange::Kind::told, fact);
  return true;
}

size_t KnowledgeBase::retract(const SExpr& pattern) {
  std::vector<SExpr> removed;
  std::vector<SExpr> kept;
  for (SExpr& f : facts_) {
    Bindings b;
    (unify(pattern, f, b) ? removed : kept).push_back(std::move(f));
  }
  facts_ = std::move(kept);
  if (removed.empty()) return 0;
  ++revision_;
  for (const SExpr& f : removed) publish(KbChange::Kind::retracted, f);
  return removed.size();
}

std::vector<Bindings> KnowledgeBase::ask(const SExpr& pattern, const Bindings& given) const {
  std::vector<Bindings> out;
  const SExpr p = substitute(pattern, given);
  auto try_fact = [&](const SExpr& f) {
    Bindings b = given;
    if (unify(p, f, b)) out.push_back(std::move(b));
  };
  for (const SExpr& f : facts_) try_fact(f);
  // Frame facts have three items; skip the frame walk for any other shape.
  if (p.is_list() && p.items.size() == 3) {
    const SExpr& who = p.items[1];
    if (who.is_symbol() && !who.is_variable()) {
      if (frames_.count(who.text))
        for (const SExpr& f : frame_facts(who.text)) try_fact(f);
    } else {
      for (const auto& [name, frame] : frames_)
        for (const SExpr& f : frame_facts(name)) try_fact(f);
    }
  }
  return out;
}

std::vector<Bindings> KnowledgeBase::ask_all(const std::vector<SExpr>& patterns, const Bindings& given) const {
  std::vector<Bindings> partial{given};
  for (const SExpr& p : patterns) {
    std::vector<Bindings> next;
    for (const Bindings& b : partial) {
      if ((p.head() == "=" || p.head() == "!=") && p.size() == 3) {
        // A test on bound values, not a query: (= ?color any) picks a method for "any colour".
        if (same_term(substitute(p[1], b), substitute(p[2], b)) == (p.head() == "=")) next.push_back(b);
        continue;
      }
      if (p.head() == "not" && p.size() == 2) {
        if (ask(p[1], b).empty()) next.push_back(b);
        continue;
      }
      std::vector<Bindings> more = ask(p, b);
      next.insert(next.end(), std::make_move_iterator(more.begin()), std::make_move_iterator(more.end()));
    }
    partial = std::move(next);
    if (partial.empty()) break;
  }
  return partial;
}

// ---- changes ----

int KnowledgeBase::subscribe(SExpr pattern, Subscriber fn) {
  subscriptions_.push_back({next_subscription_, std::move(pattern), std::move(fn)});
  return next_subscription_++;
}

void KnowledgeBase::unsubscribe(int id) {
  std::erase_if(subscriptions_, [id](const Subscription& s) { return s.id == id; });
}

void KnowledgeBase::publish(KbChange::Kind kind, const SExpr& fact) {
  // A copy: a subscriber may subscribe or unsubscribe from inside its callback.
  const std::vector<Subscription> subs = subscriptions_;
  for (const Subscription& s : subs) {
    Bindings b;
    if (unify(s.pattern, fact, b)) s.fn(KbChange{kind, fact, revision_});
  }
}

void KnowledgeBase::publish_difference(const std::vector<SExpr>& before, const std::vector<SExpr>& after) {
  std::vector<SExpr> gone, added;
  for (const SExpr& f : before)
    if (!contains(after, f)) gone.push_back(f);
  for (const SExpr& f : after)
    if (!contains(before, f)) added.push_back(f);
  if (gone.empty() && added.empty()) return;
  ++revision_;
  for (const SExpr& f : gone) publish(KbChange::Kind::retracted, f);
  for (const SExpr& f : added) publish(KbChange::Kind::told, f);
}

KbSnapshot KnowledgeBase::snapshot() const {
  KbSnapshot s;
  s.revision = revision_;
  s.facts = facts_;
  for (const auto& [name, frame] : frames_) {
    std::vector<SExpr> some = frame_facts(name);
    s.facts.insert(s.facts.end(), some.begin(), some.end());
  }
  std::sort(s.facts.begin(), s.facts.end(), term_less);
  return s;
}

}  // namespace fovea::seq
