// Strict JSON reading for graph files: nlohmann's DOM parser keeps the last of duplicate keys
// silently (DESIGN §4), so a SAX handler builds the document and reports duplicates with their
// JSON pointer; syntax errors get a line and column computed from the byte offset.
#include <set>

#include "engine/graph.hpp"

namespace fovea {

namespace {

class StrictSax final : public nlohmann::json_sax<json> {
 public:
  StrictSax(json& root, std::vector<JsonError>& errors) : root_(root), errors_(errors) {}

  bool null() override { return put(nullptr); }
  bool boolean(bool v) override { return put(v); }
  bool number_integer(number_integer_t v) override { return put(v); }
  bool number_unsigned(number_unsigned_t v) override { return put(v); }
  bool number_float(number_float_t v, const string_t&) override { return put(v); }
  bool string(string_t& v) override { return put(v); }
  bool binary(binary_t& v) override { return put(json::binary(v)); }
  bool start_object(std::size_t) override {
    json* j = place(json::object());
    stack_.push_back({j, {}, {}});
    return true;
  }
  bool key(string_t& k) override {
    Frame& f = stack_.back();
    if (!f.keys.insert(k).second) {
      errors_.push_back({"duplicate key \"" + k + "\" (a JSON object may name a key only once)", pointer() + "/" + pointer_escape(k), 0, 0});
    }
    f.key = k;
    return true;
  }
  bool end_object() override {
    stack_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override {
    json* j = place(json::array());
    stack_.push_back({j, {}, {}});
    return true;
  }
  bool end_array() override {
    stack_.pop_back();
    return true;
  }
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception& ex) override {
    syntax_error_ = ex.what();
    return false;
  }
  const std::string& syntax_error() const { return syntax_error_; }

 private:
  struct Frame {
    json* value;
    std::set<std::string> keys;
    std::string key;
  };

  json* place(json v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    json& parent = *stack_.back().value;
    if (parent.is_array()) {
      parent.push_back(std::move(v));
      return &parent.back();
    }
    json& slot = parent[stack_.back().key];  // a duplicate keeps the last value, but was reported
    slot = std::move(v);
    return &slot;
  }
  bool put(json v) {
    place(std::move(v));
    return true;
  }
  std::string pointer() const {
    std::string p;
    for (size_t i = 0; i + 1 <= stack_.size(); ++i) {
      if (i == 0) continue;
      const Frame& parent = stack_[i - 1];
      if (parent.value->is_array()) p += "/" + std::to_string(parent.value->size() - 1);
      else p += "/" + pointer_escape(parent.key);
    }
    return p;
  }

  json& root_;
  std::vector<JsonError>& errors_;
  std::vector<Frame> stack_;
  std::string syntax_error_;
};

// "[json.exception.parse_error.101] parse error at line 3, column 5: syntax error ..." → the
// sentence after the position, which is what a person needs.
std::string clean_message(const std::string& what) {
  auto colon = what.find(": ");
  std::string m = colon == std::string::npos ? what : what.substr(colon + 2);
  return m;
}

}  // namespace

bool parse_json_strict(std::string_view text, json& out, std::vector<JsonError>& errors) {
  out = json();
  size_t before = errors.size();
  StrictSax sax(out, errors);
  bool ok = json::sax_parse(text.begin(), text.end(), &sax, nlohmann::detail::input_format_t::json, true, true);
  if (!ok) {
    // Find the line/column of the failing byte from nlohmann's message ("at line L, column C").
    int line = 0, column = 0;
    const std::string& w = sax.syntax_error();
    if (auto at = w.find("at line "); at != std::string::npos)
      std::sscanf(w.c_str() + at, "at line %d, column %d", &line, &column);  // NOLINT(cert-err34-c)
    std::string msg = clean_message(w);
    if (msg.empty()) msg = "not valid JSON";
    errors.push_back({"not valid JSON: " + msg, "", line, column});
    out = json();
    return false;
  }
  return errors.size() == before;
}

}  // namespace fovea
