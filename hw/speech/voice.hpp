#pragma once
// The robot's voice: text to 16-bit mono PCM through espeak-ng (DESIGN §10, §15).
//
// espeak-ng keeps its state in globals — one voice, one output mode, one sample callback per
// process — so Voice is its single owner: one instance per process, every call under its mutex,
// and each synthesis sets voice, rate and pitch afresh, so nodes with different voices can share
// it. espeak-ng runs in synchronous mode and hands its samples to a callback; playing them or
// writing a WAV file is the caller's business (hw/speech/wav.hpp, hw/speech/audio_out.hpp).

#include <cstdint>
#include <filesystem>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace fovea::hw::speech {

struct VoiceSettings {
  std::string voice = "en";  // an espeak-ng voice or language (`espeak-ng --voices`), e.g. en-us, de, en+f3
  int rate = 175;            // words per minute (espeak-ng accepts 80…450)
  int pitch = 50;            // 0…100, 50 = the voice's own
};

struct Pcm {
  std::vector<int16_t> samples;  // mono
  int sample_rate = 0;           // Hz
  double duration() const;       // s
};

class Voice {
 public:
  // The process's voice, espeak-ng initialised on first use with its data from `data_dir`
  // (a folder holding espeak-ng's `phontab`, or one with an `espeak-ng-data` folder in it); empty
  // means espeak-ng's own choice: $ESPEAK_DATA_PATH, else the installed espeak-ng-data. Throws
  // ConfigError when the data cannot be loaded, or when `data_dir` differs from the folder the
  // process already speaks with (espeak-ng holds one at a time).
  static Voice& instance(const std::filesystem::path& data_dir = {});

  // Throws ConfigError naming the voice when espeak-ng has no such voice or the settings are out
  // of range.
  void check(const VoiceSettings& s);
  // The samples for `text` (UTF-8, plain text), at sample_rate(). Throws ConfigError for bad
  // settings and std::runtime_error when espeak-ng fails.
  Pcm synthesize(std::string_view text, const VoiceSettings& s);

  int sample_rate() const { return sample_rate_; }
  const std::filesystem::path& data_dir() const { return data_dir_; }

  Voice(const Voice&) = delete;
  Voice& operator=(const Voice&) = delete;

 private:
  Voice() = default;
  void select_locked(const VoiceSettings& s);
  std::mutex mu_;
  std::filesystem::path data_dir_;  // what espeak-ng reports it loaded
  int sample_rate_ = 0;
  std::string current_voice_;       // skip reloading the voice when it did not change
};

}  // namespace fovea::hw::speech
