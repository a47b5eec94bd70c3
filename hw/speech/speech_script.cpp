#include "hw/speech/speech_script.hpp"

#include <charconv>
#include <cmath>
#include <fstream>
#include <sstream>

namespace fovea::hw {

namespace {

constexpr const char* kSpace = " \t\r";

std::string trimmed(const std::string& s) {
  const size_t a = s.find_first_not_of(kSpace);
  if (a == std::string::npos) return {};
  return s.substr(a, s.find_last_not_of(kSpace) - a + 1);
}

}  // namespace

NodeSpec SpeechScript::spec() {
  return SpecBuilder("speech.script",
                     "sentences people say to the robot, from a file of \"seconds<TAB>sentence\" lines")
      .source(SourceKind::file)
      .output(kText, "text", "one line's sentence, at its time on the engine clock")
      .path("path", nullptr, "the script: \"seconds<TAB>sentence\" per line, seconds since the source started")
      .number("tick", 0.05, 0.001, 10, "how often (s) the source looks at the clock: a sentence is at most this late");
}

std::vector<SpeechScript::Line> SpeechScript::parse(const std::string& content, const std::string& name) {
  std::vector<Line> lines;
  std::istringstream in(content);
  std::string raw;
  for (int number = 1; std::getline(in, raw); ++number) {
    const std::string line = trimmed(raw);
    if (line.empty() || line[0] == '#') continue;
    const std::string where = name + ":" + std::to_string(number) + ": ";
    Line l;
    const char* end = line.data() + line.size();
    auto [after, ec] = std::from_chars(line.data(), end, l.at);
    if (ec != std::errc() || after == line.data() || (after != end && *after != '\t' && *after != ' '))
      throw ConfigError(where + "expected \"seconds<TAB>sentence\", got \"" + line + "\"");
    if (!std::isfinite(l.at) || l.at < 0) throw ConfigError(where + "the time must be 0 s or later");
    if (!lines.empty() && l.at < lines.back().at)
      throw ConfigError(where + "the time " + trimmed(line.substr(0, static_cast<size_t>(after - line.data()))) +
                        " s is earlier than the line before it");
    l.text = trimmed(std::string(after, end));
    if (l.text.empty()) throw ConfigError(where + "no sentence after the time");
    lines.push_back(std::move(l));
  }
  return lines;
}

std::vector<SpeechScript::Line> SpeechScript::load(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError("speech.script: cannot read " + path);
  std::ostringstream content;
  content << in.rdbuf();
  return parse(content.str(), path);
}

void SpeechScript::configure(const Params& p) {
  lines_ = load(p.get<std::string>("path"));
  tick_ = p.get<double>("tick");
  next_ = 0;
  start_.reset();
}

void SpeechScript::process(Context& ctx) {
  if (next_ >= lines_.size()) {
    ctx.end_of_stream();
    return;
  }
  const double t = ctx.wave().stamp;
  if (!start_) start_ = t;
  // Ticks add up in floating point: a line at 1.0 s must not slip to the next tick at 0.999999.
  if (t - *start_ + 1e-9 < lines_[next_].at) return;  // nothing due: no wave
  ctx.out(kText, Text{lines_[next_].text});
  ++next_;
}

}  // namespace fovea::hw
