#include "sequencer/sexpr.hpp"

#include <charconv>
#include <fstream>
#include <sstream>

namespace fovea::seq {

std::string Location::str() const {
  return (file.empty() ? std::string("<input>") : file) + ":" + std::to_string(line) + ":" + std::to_string(column);
}

SyntaxError::SyntaxError(Location where, const std::string& message)
    : std::runtime_error(where.str() + ": " + message), where_(std::move(where)), message_(message) {}

std::string_view SExpr::head() const {
  if (kind != Kind::list || items.empty() || !items[0].is_symbol()) return {};
  return items[0].text;
}

std::string SExpr::str() const {
  switch (kind) {
    case Kind::symbol:
    case Kind::integer:
    case Kind::real: return text;
    case Kind::string: {
      std::string out = "\"";
      for (char c : text) {
        if (c == '"' || c == '\\') out += '\\';
        out += c;
      }
      return out + "\"";
    }
    case Kind::list: {
      std::string out = "(";
      for (size_t i = 0; i < items.size(); ++i) out += (i ? " " : "") + items[i].str();
      return out + ")";
    }
  }
  return {};
}

namespace {

bool delimiter(char c) {
  return c == '(' || c == ')' || c == '"' || c == ';' || c == ' ' || c == '\t' || c == '\n' || c == '\r' ||
         c == '\f' || c == '\v';
}

// An atom that reads completely as a number is one; anything else (`1st`, `-`, `+x`) is a symbol.
void classify_atom(SExpr& atom) {
  const std::string& t = atom.text;
  const char* b = t.data();
  const char* e = b + t.size();
  if (*b == '+') ++b;  // from_chars does not take a leading '+'
  if (b == e) return;
  int64_t i = 0;
  if (auto r = std::from_chars(b, e, i); r.ec == std::errc() && r.ptr == e) {
    atom.kind = SExpr::Kind::integer;
    atom.integer = i;
    atom.real = static_cast<double>(i);
    return;
  }
  double d = 0;
  if (auto r = std::from_chars(b, e, d); r.ec == std::errc() && r.ptr == e) {
    atom.kind = SExpr::Kind::real;
    atom.real = d;
  }
}

class Reader {
 public:
  Reader(std::string_view text, const std::string& file, ReadOptions options)
      : text_(text), file_(file), options_(options) {}

  std::vector<SExpr> all() {
    std::vector<SExpr> top;
    std::vector<SExpr> open;  // lists being read, innermost last
    for (;;) {
      skip_space();
      if (pos_ >= text_.size()) break;
      char c = text_[pos_];
      if (c == '(') {
        if (static_cast<int>(open.size()) >= options_.max_depth)
          throw SyntaxError(here(), "lists nested deeper than " + std::to_string(options_.max_depth));
        SExpr list;
        list.where = here();
        advance();
        open.push_back(std::move(list));
        continue;
      }
      if (c == ')') {
        if (open.empty()) throw SyntaxError(here(), "unexpected ')' with no list open");
        advance();
        SExpr done = std::move(open.back());
        open.pop_back();
        place(std::move(done), open, top);
        continue;
      }
      place(c == '"' ? string() : atom(), open, top);
    }
    if (!open.empty())
      throw SyntaxError(open.back().where, "'(' is never closed (end of input reached)");
    return top;
  }

 private:
  static void place(SExpr e, std::vector<SExpr>& open, std::vector<SExpr>& top) {
    if (open.empty()) top.push_back(std::move(e));
    else open.back().items.push_back(std::move(e));
  }

  Location here() const { return {file_, line_, column_}; }

  void advance() {
    if (text_[pos_] == '\n') {
      ++line_;
      column_ = 1;
    } else {
      ++column_;
    }
    ++pos_;
  }

  void skip_space() {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == ';') {
        while (pos_ < text_.size() && text_[pos_] != '\n') advance();
      } else if (delimiter(c) && c != '(' && c != ')' && c != '"') {
        advance();
      } else {
        break;
      }
    }
  }

  SExpr string() {
    SExpr s;
    s.kind = SExpr::Kind::string;
    s.where = here();
    advance();  // opening quote
    for (;;) {
      if (pos_ >= text_.size()) throw SyntaxError(s.where, "string is never closed (end of input reached)");
      char c = text_[pos_];
      if (c == '"') {
        advance();
        return s;
      }
      if (c == '\\') {
        advance();
        if (pos_ >= text_.size()) throw SyntaxError(s.where, "string is never closed (end of input reached)");
        char e = text_[pos_];
        if (e == 'n') s.text += '\n';
        else if (e == 't') s.text += '\t';
        else if (e == '"' || e == '\\') s.text += e;
        else throw SyntaxError(here(), std::string("unknown escape '\\") + e + "' in a string (use \\\" \\\\ \\n \\t)");
        advance();
        continue;
      }
      s.text += c;
      advance();
    }
  }

  SExpr atom() {
    SExpr a;
    a.kind = SExpr::Kind::symbol;
    a.where = here();
    while (pos_ < text_.size() && !delimiter(text_[pos_])) {
      unsigned char c = static_cast<unsigned char>(text_[pos_]);
      if (c < 0x20 || c == 0x7f) throw SyntaxError(here(), "control character " + std::to_string(c) + " in a symbol");
      a.text += text_[pos_];
      advance();
    }
    classify_atom(a);
    return a;
  }

  std::string_view text_;
  const std::string& file_;
  ReadOptions options_;
  size_t pos_ = 0;
  int line_ = 1, column_ = 1;
};

}  // namespace

std::vector<SExpr> read_all(std::string_view text, const std::string& file, ReadOptions options) {
  return Reader(text, file, options).all();
}

SExpr read_one(std::string_view text, const std::string& file, ReadOptions options) {
  std::vector<SExpr> all = read_all(text, file, options);
  if (all.empty()) throw SyntaxError(Location{file, 1, 1}, "expected an expression, found none");
  if (all.size() > 1) throw SyntaxError(all[1].where, "expected one expression, found another after it");
  return std::move(all[0]);
}

std::vector<SExpr> read_file(const std::string& path, ReadOptions options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw SyntaxError(Location{path, 1, 1}, "cannot open the file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return read_all(ss.str(), path, options);
}

}  // namespace fovea::seq
