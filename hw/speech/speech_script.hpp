#pragma once
// speech.script — what people say to the robot, read from a file: the stand-in for a speech
// recogniser. Feed its `text` into hw.speech's `heard` input (each line becomes `speech.heard`),
// or into anything that takes text.
//
// Inputs:   none (source)
// Outputs:  text (text)  one line's sentence, in the first wave at or after its time
// Params:   path (path, required)  the script: one "seconds<TAB>sentence" per line, seconds since
//                 the source started on the engine clock (virtual in deterministic runs),
//                 non-decreasing; spaces may stand for the tab; blank lines and lines starting
//                 with '#' are skipped
//           tick (number 0.001…10 s, default 0.05)  how often the source looks at the clock: a
//                 sentence comes out at most one tick late, and sentences due at the same time
//                 come out one tick apart, in file order
// Events:   none. The stream ends after the last sentence.
//
// A malformed line is a ConfigError naming the file and line.

#include <optional>
#include <string>
#include <vector>

#include "engine/node.hpp"

namespace fovea::hw {

class SpeechScript final : public Node {
 public:
  static constexpr Out<Text> kText{0};
  static NodeSpec spec();

  struct Line {
    double at = 0;  // s since the source started
    std::string text;
  };
  // Parses a script; throws ConfigError naming `name` and the line.
  static std::vector<Line> parse(const std::string& content, const std::string& name);
  // Reads and parses the file at `path`; throws ConfigError when it cannot be read or parsed.
  static std::vector<Line> load(const std::string& path);

  void configure(const Params& p) override;
  void process(Context& ctx) override;
  double period() const override { return tick_; }

 private:
  std::vector<Line> lines_;
  size_t next_ = 0;
  std::optional<double> start_;  // stamp of the first wave
  double tick_ = 0.05;
};

}  // namespace fovea::hw
