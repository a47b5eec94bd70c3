#pragma once
// A problem found in a graph file: where (file, JSON pointer, line/column when known) and a sentence.

#include <string>
#include <vector>

namespace fovea {

struct Diagnostic {
  std::string file;
  std::string pointer;  // JSON pointer into `file`, e.g. /nodes/seg/params/space
  std::string message;
  int line = 0, column = 0;  // 0 when unknown
};
std::string format(const Diagnostic& d);  // "file:line:col: /pointer: message"

using Diagnostics = std::vector<Diagnostic>;

// Escapes a key for use in a JSON pointer (RFC 6901: ~ → ~0, / → ~1).
std::string pointer_escape(const std::string& key);

}  // namespace fovea
