// Fuzz target for the S-expression reader (sequencer/sexpr.hpp, DESIGN §12): any bytes give
// expressions or a SyntaxError with a place inside the input; what was read prints back to text
// that reads again to the same print (the reader and str() agree), and nothing crashes or
// overflows the stack however deep the nesting.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "sequencer/sexpr.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace fovea::seq;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  std::vector<SExpr> all;
  try {
    all = read_all(text, "fuzz.rap");
  } catch (const SyntaxError& e) {
    if (e.where().line < 1 || e.where().column < 1 || e.where().file != "fuzz.rap") std::abort();
    return 0;
  }
  for (const SExpr& e : all) {
    const std::string printed = e.str();
    const SExpr again = read_one(printed);  // must not throw: str() writes valid syntax
    if (again.str() != printed) std::abort();
  }
  return 0;
}
