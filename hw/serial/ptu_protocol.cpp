#include "hw/serial/ptu_protocol.hpp"

#include <charconv>
#include <cmath>
#include <numbers>

namespace fovea::hw::ptu {

namespace {

constexpr double kRadPerArcsec = std::numbers::pi / (180.0 * 3600.0);
constexpr size_t kEchoesKept = 8;

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; }
bool is_eol(char c) { return c == '\r' || c == '\n'; }
bool is_printable(char c) { return c == '\t' || (c >= 0x20 && c < 0x7f); }
char upper(char c) { return c >= 'a' && c <= 'z' ? static_cast<char>(c - 'a' + 'A') : c; }

std::string_view trim(std::string_view s) {
  while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_space(s.back())) s.remove_suffix(1);
  return s;
}

bool all_printable(std::string_view s) {
  for (char c : s)
    if (!is_printable(c)) return false;
  return true;
}

bool equal_nocase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (upper(a[i]) != upper(b[i])) return false;
  return true;
}

// A `*` or `!` reply with its text; control bytes inside make the whole line garbage.
ReplyItem reply_line(char marker, std::string_view line) {
  std::string_view text = trim(line.substr(1));
  if (!all_printable(text)) return {ReplyItem::Kind::garbage, std::string(line), 0};
  return {marker == '*' ? ReplyItem::Kind::ok : ReplyItem::Kind::error, std::string(text), 0};
}

}  // namespace

std::string format_command(std::string_view op) { return std::string(op) + kDelimiter; }

std::string format_command(std::string_view op, long value) {
  return std::string(op) + std::to_string(value) + kDelimiter;
}

void ReplyParser::expect_echo(std::string_view command) {
  std::string_view c = trim(command);
  if (c.empty()) return;
  echoes_.emplace_back(c);
  if (echoes_.size() > kEchoesKept) echoes_.pop_front();
}

bool ReplyParser::take_echo(std::string_view chunk) {
  std::string_view c = trim(chunk);
  for (size_t i = 0; i < echoes_.size(); ++i) {
    if (equal_nocase(c, echoes_[i])) {
      // Echoes come in order: the ones before this were not echoed (echo was off) or were lost.
      echoes_.erase(echoes_.begin(), echoes_.begin() + static_cast<std::ptrdiff_t>(i) + 1);
      return true;
    }
  }
  return false;
}

void ReplyParser::feed(std::string_view bytes, std::vector<ReplyItem>& out) {
  buf_.append(bytes);
  std::string_view rest(buf_);
  for (;;) {
    while (!rest.empty() && is_space(rest.front())) rest.remove_prefix(1);
    if (rest.empty()) break;
    char c = rest.front();
    if (c == '!' || c == '*') {
      if (c == '!' && rest.size() < 2) break;  // `!P`, `!T` or `! message`: wait for the next byte
      if (c == '!' && (upper(rest[1]) == 'P' || upper(rest[1]) == 'T')) {
        out.push_back({ReplyItem::Kind::limit, {}, upper(rest[1])});
        rest.remove_prefix(2);
        continue;
      }
      size_t eol = 0;
      while (eol < rest.size() && !is_eol(rest[eol])) ++eol;
      if (eol == rest.size()) break;  // the CR has not arrived yet
      out.push_back(reply_line(c, rest.substr(0, eol)));
      rest.remove_prefix(eol);
      continue;
    }
    // Text that is not a reply: the echo of a command, or garbage. It ends where a reply starts
    // or at the end of the line.
    size_t end = 0;
    while (end < rest.size() && rest[end] != '*' && rest[end] != '!' && !is_eol(rest[end])) ++end;
    if (end == rest.size()) break;
    if (!take_echo(rest.substr(0, end))) out.push_back({ReplyItem::Kind::garbage, std::string(rest.substr(0, end)), 0});
    rest.remove_prefix(end);
  }
  if (rest.size() > kMaxReply) {
    out.push_back({ReplyItem::Kind::garbage, std::string(rest), 0});
    rest = {};
  }
  buf_.erase(0, buf_.size() - rest.size());
}

void ReplyParser::flush(std::vector<ReplyItem>& out) {
  if (!trim(buf_).empty() && !take_echo(buf_)) out.push_back({ReplyItem::Kind::garbage, buf_, 0});
  buf_.clear();
}

void ReplyParser::reset() {
  buf_.clear();
  echoes_.clear();
}

std::optional<double> first_number(std::string_view result) {
  std::string_view s = result;
  while (!s.empty()) {
    while (!s.empty() && is_space(s.front())) s.remove_prefix(1);
    size_t n = 0;
    while (n < s.size() && !is_space(s[n])) ++n;
    std::string_view token = s.substr(0, n);
    s.remove_prefix(n);
    while (!token.empty() && (token.back() == ',' || token.back() == ';' || token.back() == ':'))
      token.remove_suffix(1);
    if (!token.empty() && token.front() == '+') token.remove_prefix(1);
    double v = 0;
    auto [end, ec] = std::from_chars(token.data(), token.data() + token.size(), v);
    if (ec == std::errc() && end == token.data() + token.size() && !token.empty() && std::isfinite(v)) return v;
  }
  return std::nullopt;
}

std::optional<long> parse_steps(std::string_view result) {
  std::optional<double> v = first_number(result);
  if (!v || *v != std::trunc(*v) || std::abs(*v) > 1e9) return std::nullopt;
  return static_cast<long>(*v);
}

double steps_to_rad(double steps, double arcsec_per_step) { return steps * arcsec_per_step * kRadPerArcsec; }

double rad_to_steps(double rad, double arcsec_per_step) { return rad / (arcsec_per_step * kRadPerArcsec); }

std::string printable(std::string_view bytes) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (char c : bytes) {
    if (c != '\\' && is_printable(c)) {
      out += c;
    } else {
      auto u = static_cast<unsigned char>(c);
      out += "\\x";
      out += hex[u >> 4];
      out += hex[u & 15];
    }
  }
  return out;
}

}  // namespace fovea::hw::ptu
