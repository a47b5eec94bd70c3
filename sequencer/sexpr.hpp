#pragma once
// S-expression reader for task nets (RAP notation, paper figure 19) and PDDL domain/problem files.
//
// Atoms are symbols (`goto-object`, `?objectid`, `=>`, `:strips`), numbers and double-quoted
// strings; `;` starts a comment to the end of the line. Every node keeps its file, line and
// column so that every later error (unknown skill, wrong arity, unsupported PDDL requirement) can
// say where. Symbols keep their spelling; PDDL, which is case-insensitive, folds case itself.
//
// The reader is iterative with a nesting limit, so a hostile file (the fuzz targets feed it
// arbitrary bytes) gets an error, not a stack overflow.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace fovea::seq {

struct Location {
  std::string file;  // as given to read(); may be empty for text from a socket
  int line = 1, column = 1;
  std::string str() const;  // "file:line:col"
};

struct SExpr {
  enum class Kind { list, symbol, integer, real, string };
  Kind kind = Kind::list;
  std::string text;         // symbol name, string contents, or the number as written
  int64_t integer = 0;      // Kind::integer
  double real = 0;          // Kind::real and Kind::integer
  std::vector<SExpr> items; // Kind::list
  Location where;

  bool is_list() const { return kind == Kind::list; }
  bool is_symbol() const { return kind == Kind::symbol; }
  bool is_symbol(std::string_view name) const { return kind == Kind::symbol && text == name; }
  bool is_number() const { return kind == Kind::integer || kind == Kind::real; }
  bool is_variable() const { return kind == Kind::symbol && text.size() > 1 && text[0] == '?'; }
  // The head symbol of a list, or "" (not a list, empty list, head not a symbol).
  std::string_view head() const;
  size_t size() const { return items.size(); }
  const SExpr& operator[](size_t i) const { return items.at(i); }
  // Written back in S-expression syntax, on one line (strings re-escaped).
  std::string str() const;
};

// A syntax error (or, from later stages, a semantic one) with its place in the text.
class SyntaxError : public std::runtime_error {
 public:
  SyntaxError(Location where, const std::string& message);
  const Location& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  Location where_;
  std::string message_;
};

struct ReadOptions {
  int max_depth = 256;  // deeper nesting is an error (task nets and PDDL need far less)
};

// Every top-level expression of `text`. Throws SyntaxError.
std::vector<SExpr> read_all(std::string_view text, const std::string& file = "", ReadOptions options = {});
// Exactly one expression (trailing comments and space allowed). Throws SyntaxError.
SExpr read_one(std::string_view text, const std::string& file = "", ReadOptions options = {});
// Reads a whole file; an unreadable file is a SyntaxError at line 1, column 1 of that file.
std::vector<SExpr> read_file(const std::string& path, ReadOptions options = {});

}  // namespace fovea::seq
