#pragma once
// Terms for the task-net language and the knowledge base: an S-expression whose symbols starting
// with `?` are variables. Unification binds them (DESIGN §10: methods are chosen by matching their
// context against the knowledge base); substitution writes the bindings back into a step's call.
//
// Variables appear only in patterns; knowledge-base facts and event payloads are ground, so this is
// one-sided matching with bindings carried through a conjunction, which is all a RAP context needs.

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "engine/packet.hpp"
#include "sequencer/sexpr.hpp"

namespace fovea::seq {

using Bindings = std::map<std::string, SExpr>;  // "?objectid" → value

// Builders for ground terms (the locations stay empty: these terms come from data, not a file).
SExpr symbol(std::string name);
SExpr number(double value);
SExpr list(std::vector<SExpr> items);

// Structural equality, ignoring locations; numbers compare by value (2 == 2.0).
bool same_term(const SExpr& a, const SExpr& b);
// Total order for sorting facts stably: by the written text.
bool term_less(const SExpr& a, const SExpr& b);

// Matches `pattern` against the ground `value`, extending `b`; false leaves `b` unspecified.
// `?_` matches anything and binds nothing.
bool unify(const SExpr& pattern, const SExpr& value, Bindings& b);
// Replaces bound variables; unbound ones stay as they are.
SExpr substitute(const SExpr& pattern, const Bindings& b);
// The first variable of `term` not bound in `b`, if any.
std::optional<std::string> unbound_variable(const SExpr& term, const Bindings& b);

// JSON payload values as terms: strings become symbols, numbers numbers, arrays lists,
// booleans `true`/`false`; objects and null have no symbolic form (nullopt).
std::optional<SExpr> term_from_json(const json& value);
// Terms as JSON for command arguments: symbols become strings, lists arrays.
json term_to_json(const SExpr& term);

}  // namespace fovea::seq
