#pragma once
// Text orders → agenda entries (DESIGN §10): the sentences people give the robot through the
// control socket (`agenda.order`) or speech (`speech.heard`), by a small grammar (docs/sequencer.md):
//
//   order    := bring | search | clean-up | follow
//   bring    := "bring" [amount] things "from" place "to" place
//   search   := ("search" | "find") ["for"] [amount] things
//   clean-up := "clean" "up" [place]
//   follow   := "follow" "me"
//   amount   := "all" | "the" | "a" | "an" | number       (digits or one … twenty)
//   things   := [colour] type                             (singular or plural: ball, balls, box, boxes)
//   place    := ("stock" | "table" | "shelf") number
//
// Case and trailing punctuation are ignored, a leading "please" too. The entries call RAPs of
// these names: (bring COUNT TYPE COLOUR FROM TO), (search-objects COUNT TYPE COLOUR), (clean-up
// PLACE), (follow-me) — COUNT is `all` or a number, COLOUR `any` when none is said, places are
// symbols like stock-1, and (clean-up here) when no place is said.

#include <stdexcept>
#include <string>

#include "sequencer/sexpr.hpp"

namespace fovea::seq {

struct Order {
  std::string verb;  // bring, search, clean-up, follow
  SExpr entry;       // the agenda entry, e.g. (bring all cylinder blue stock-1 stock-2)
};

// Says which word (1-based; 0 = the end of the order) and what was expected there.
class OrderError : public std::runtime_error {
 public:
  OrderError(int word, const std::string& message) : std::runtime_error(message), word_(word) {}
  int word() const { return word_; }

 private:
  int word_;
};

Order parse_order(const std::string& text);

}  // namespace fovea::seq
