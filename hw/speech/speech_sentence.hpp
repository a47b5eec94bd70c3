#pragma once
// speech.sentence — one sentence the robot is to say: the `say` skill's behaviour
// (graphs/behaviours/speech/say.json) adds it, wired into the base's hw.speech, for each
// (say "...") of a task net. A new sentence is a new node configuration, so every activation of
// `say` says its sentence once.
//
// Inputs:   none (source)
// Outputs:  text (text)  the sentence, in the node's first wave; the stream ends after it
// Params:   text (string, required)  what to say; blank is a ConfigError (nothing would be said,
//                 and the skill waiting for speech.said would never end)
// Events:   none (hw.speech reports speech.said when it has said it)

#include <string>

#include "engine/node.hpp"

namespace fovea::hw {

class SpeechSentence final : public Node {
 public:
  static constexpr Out<Text> kText{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;
  // A source needs a clock to be ticked by; one wave is all it uses.
  double period() const override { return 0.05; }

 private:
  std::string text_;
  bool said_ = false;
};

}  // namespace fovea::hw
