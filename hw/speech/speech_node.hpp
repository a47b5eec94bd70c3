#pragma once
// hw.speech — the robot's voice and ears: says each text it receives through espeak-ng, into a
// WAV file or to the loudspeaker, and reports what it heard (a stand-in for speech recognition).
//
// Inputs:   text  (text, trigger, optional)  a sentence to say
//           heard (text, trigger, optional)  a sentence a person said to the robot (from
//                 speech.script, a recogniser, a test); every packet becomes `speech.heard`
//           Both inputs are optional, so they may come from different sources.
// Outputs:  none
// Params:   output (wav|audio|none, default audio)  where speech goes: WAV files, the default
//                 sound device (PulseAudio, ALSA or OSS through libpcaudio), or nowhere (events only)
//           path (path, default "")  wav: file name pattern, relative to the graph file; %d,
//                 %3d, %03d stand for the utterance number (0, 1, … since configure), %% for a '%',
//                 e.g. "${out}/speech_%03d.wav"; without a %d every utterance overwrites one file
//           voice (string, default "en", dynamic)  espeak-ng voice or language: en-us, de, en+f3, …
//           rate (integer 80…450, default 175, dynamic)  words per minute
//           pitch (integer 0…100, default 50, dynamic)
//           data (path, default "")  espeak-ng data folder; "" = $ESPEAK_DATA_PATH or the installed
//                 espeak-ng-data (one per process: every hw.speech node must agree)
//           queue (integer 1…100, default 8)  audio: sentences waiting behind the one playing;
//                 beyond that the oldest waiting one is dropped
//           heard (string, default "", dynamic)  the control-request stand-in for recognition:
//                 each change to a non-empty value while the node runs publishes `speech.heard`
//                 (`fovea ctl param.set speech heard "bring the red ball"`); setting the same
//                 sentence again is no change, so to hear it twice set "" in between
// Events:   speech.said {text, duration, output, file?, played?, reason?}  one per sentence said:
//                 duration in s of the speech; wav: the file written; audio: played = whether it
//                 was heard to the end, reason = why not (no audio device, dropped, interrupted)
//           speech.heard {text, from}  from = "input" or "control"
//           speech.audio_unavailable {message}  audio: the sound device cannot be opened; once
//                 per outage (also logged) — the node keeps running and reports played = false
//
// Synthesis runs inside process(): about 0.12 ms per character, 6 ms for a 10-word sentence and
// 14 ms for a 20-word one (docs/speech.md), less than a frame period at 30 Hz, so wav and none
// emit `speech.said` in the wave that carried the text, in wave order, deterministic. Playing a
// sentence lasts seconds: in audio mode a thread of the node's own (hw/speech/loudspeaker.hpp)
// plays it and publishes `speech.said` on the event bus when it has been heard, with the seq and
// epoch of the wave that asked for it and the engine time when it ended; deactivation cuts it.
// `speech.heard` from the `heard` parameter is published by update(), between two waves.
// Empty or blank text is ignored. Errors: a bad voice, rate or data folder is a ConfigError at
// configure (and fails an update); a WAV file that cannot be written fails that wave.

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "engine/node.hpp"
#include "hw/speech/loudspeaker.hpp"
#include "hw/speech/voice.hpp"

namespace fovea::hw {

class Speech final : public Node {
 public:
  static constexpr In<Text> kText{0};
  static constexpr In<Text> kHeard{1};
  static NodeSpec spec();

  Speech() = default;
  ~Speech() override;
  void configure(const Params& p) override;
  void update(const Params& p) override;
  void activate() override;
  void deactivate() override;
  void finalize() override;
  void process(Context& ctx) override;

  // The file name for utterance `n`: the pattern with %d, %Nd or %0Nd replaced by n and %% by
  // '%'. Throws std::invalid_argument on any other directive.
  static std::string utterance_file(const std::string& pattern, int64_t n);

 private:
  enum class Output { wav, audio, none };
  void publish(std::string name, json payload, int64_t seq, uint64_t epoch);
  speech::Voice* voice_ = nullptr;
  speech::VoiceSettings settings_;
  Output output_ = Output::audio;
  std::string pattern_;
  size_t queue_ = 8;
  std::string heard_;          // the `heard` parameter's current value
  int64_t said_ = 0;           // utterances since configure (numbers the files)
  // Of the last wave seen, for events published outside a wave (also read on the loudspeaker's thread).
  std::atomic<uint64_t> last_epoch_{0};
  std::unique_ptr<speech::Loudspeaker> loudspeaker_;  // audio, while active
};

}  // namespace fovea::hw
