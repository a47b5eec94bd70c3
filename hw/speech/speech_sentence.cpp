#include "hw/speech/speech_sentence.hpp"

namespace fovea::hw {

NodeSpec SpeechSentence::spec() {
  return SpecBuilder("speech.sentence", "one sentence for hw.speech to say (the say skill), then the end of the stream")
      .source(SourceKind::file)
      .output(kText, "text", "the sentence, once")
      .text("text", nullptr, "what to say");
}

void SpeechSentence::configure(const Params& p) {
  text_ = p.get<std::string>("text");
  if (text_.find_first_not_of(" \t\r\n") == std::string::npos)
    throw ConfigError("text: blank; the robot would say nothing");
  said_ = false;
}

void SpeechSentence::process(Context& ctx) {
  if (said_) {
    ctx.end_of_stream();
    return;
  }
  ctx.out(kText, Text{text_});
  said_ = true;
}

}  // namespace fovea::hw
