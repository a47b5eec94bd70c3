#include "sequencer/orders.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <optional>
#include <vector>

#include "sequencer/term.hpp"

namespace fovea::seq {

namespace {

constexpr std::array kColours = {"red", "green", "blue", "yellow", "orange", "white", "black"};
// Singular and plural of each object type the vision server classifies.
constexpr std::array<std::array<const char*, 2>, 5> kTypes = {
    {{"ball", "balls"}, {"cylinder", "cylinders"}, {"box", "boxes"}, {"cube", "cubes"}, {"bottle", "bottles"}}};
constexpr std::array kPlaces = {"stock", "table", "shelf"};
constexpr std::array kNumbers = {"zero",    "one",     "two",       "three",    "four",     "five",    "six",
                                 "seven",   "eight",   "nine",      "ten",      "eleven",   "twelve",  "thirteen",
                                 "fourteen", "fifteen", "sixteen",  "seventeen", "eighteen", "nineteen", "twenty"};

template <size_t N>
bool one_of(const std::string& w, const std::array<const char*, N>& words) {
  return std::any_of(words.begin(), words.end(), [&](const char* x) { return w == x; });
}

template <size_t N>
std::string listing(const std::array<const char*, N>& words) {
  std::string out;
  for (const char* w : words) out += (out.empty() ? "" : ", ") + std::string(w);
  return out;
}

std::string type_listing() {
  std::string out;
  for (const auto& t : kTypes) out += (out.empty() ? "" : ", ") + std::string(t[0]);
  return out;
}

class Words {
 public:
  explicit Words(const std::string& text) {
    std::string w;
    auto flush = [&] {
      while (!w.empty() && std::ispunct(static_cast<unsigned char>(w.back()))) w.pop_back();
      if (!w.empty()) words_.push_back(w);
      w.clear();
    };
    for (char c : text) {
      if (std::isspace(static_cast<unsigned char>(c))) flush();
      else w += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    flush();
    if (!words_.empty() && words_[0] == "please") at_ = 1;
  }

  bool done() const { return at_ >= words_.size(); }
  const std::string& peek() const { return words_[at_]; }
  std::string take() { return words_[at_++]; }
  bool accept(const char* w) {
    if (done() || peek() != w) return false;
    ++at_;
    return true;
  }
  // An error at the current word: "word 4 "purple": expected ..." or "after "from": expected ...".
  [[noreturn]] void expected(const std::string& what) const {
    if (done()) {
      const std::string after = at_ == 0 ? "" : " after \"" + words_[at_ - 1] + "\"";
      throw OrderError(0, "the order ends" + after + ": expected " + what);
    }
    throw OrderError(static_cast<int>(at_ + 1), "word " + std::to_string(at_ + 1) + " \"" + peek() + "\": expected " + what);
  }
  void expect(const char* w, const std::string& why) {
    if (!accept(w)) expected("\"" + std::string(w) + "\"" + why);
  }
  void end() {
    if (!done()) expected("the end of the order");
  }

 private:
  std::vector<std::string> words_;
  size_t at_ = 0;
};

std::optional<int> number_word(const std::string& w) {
  if (!w.empty() && w.size() <= 3 && std::all_of(w.begin(), w.end(), [](char c) { return std::isdigit(static_cast<unsigned char>(c)); }))
    return std::stoi(w);
  for (size_t i = 0; i < kNumbers.size(); ++i)
    if (w == kNumbers[i]) return static_cast<int>(i);
  return std::nullopt;
}

// amount := "all" | "the" | "a" | "an" | number; nullopt when the next word is not an amount.
// "the" and "a" mean one object: the robot brings the first match.
std::optional<SExpr> amount(Words& in) {
  if (in.done()) return std::nullopt;
  if (in.accept("all")) return symbol("all");
  if (in.accept("the") || in.accept("a") || in.accept("an")) return number(1);
  if (auto n = number_word(in.peek())) {
    if (*n < 1) in.expected("a number of objects from 1 up");
    in.take();
    return number(*n);
  }
  return std::nullopt;
}

// things := [colour] type → {type, colour}; plural after a number above one is not enforced
// (people say "2 ball" too), but a type must follow a colour.
std::pair<SExpr, SExpr> things(Words& in) {
  SExpr colour = symbol("any");
  if (!in.done() && one_of(in.peek(), kColours)) colour = symbol(in.take());
  if (!in.done())
    for (const auto& t : kTypes)
      if (in.peek() == t[0] || in.peek() == t[1]) {
        in.take();
        return {symbol(t[0]), colour};
      }
  if (colour.text == "any") in.expected("a colour (" + listing(kColours) + ") or an object type (" + type_listing() + ")");
  in.expected("an object type (" + type_listing() + ")");
}

SExpr place(Words& in) {
  if (in.done() || !one_of(in.peek(), kPlaces)) in.expected("a place (" + listing(kPlaces) + ")");
  const std::string name = in.take();
  if (in.done() || !number_word(in.peek())) in.expected("the number of the " + name + ", e.g. " + name + " 1");
  const int n = *number_word(in.take());
  return symbol(name + "-" + std::to_string(n));
}

}  // namespace

Order parse_order(const std::string& text) {
  Words in(text);
  if (in.done()) in.expected("an order: bring ..., search ..., clean up, or follow me");
  Order o;
  if (in.accept("bring")) {
    o.verb = "bring";
    SExpr count = amount(in).value_or(symbol("all"));
    auto [type, colour] = things(in);
    in.expect("from", " and the place to take them from");
    SExpr from = place(in);
    in.expect("to", " and the place to bring them to");
    SExpr to = place(in);
    in.end();
    o.entry = list({symbol("bring"), count, type, colour, from, to});
  } else if (in.accept("search") || in.accept("find")) {
    o.verb = "search";
    in.accept("for");
    SExpr count = amount(in).value_or(symbol("all"));
    auto [type, colour] = things(in);
    in.end();
    o.entry = list({symbol("search-objects"), count, type, colour});
  } else if (in.accept("clean")) {
    o.verb = "clean-up";
    in.expect("up", " (clean up)");
    SExpr where = symbol("here");
    if (!in.done()) {
      in.accept("the");
      where = place(in);
    }
    in.end();
    o.entry = list({symbol("clean-up"), where});
  } else if (in.accept("follow")) {
    o.verb = "follow";
    in.expect("me", " (follow me)");
    in.end();
    o.entry = list({symbol("follow-me")});
  } else {
    in.expected("an order: bring, search, find, clean up or follow me");
  }
  return o;
}

}  // namespace fovea::seq
