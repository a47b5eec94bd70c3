#pragma once
// Sound to the loudspeaker through libpcaudio, the library espeak-ng itself plays through
// (PulseAudio, else ALSA, else OSS). Debian ships it without headers (libpcaudio0, a dependency of
// libespeak-ng1), so it is loaded at run time; where it or a sound device is missing, open()
// says which instead of failing later.

#include <cstdint>
#include <span>
#include <string>

namespace fovea::hw::speech {

// Where the loudspeaker's samples go: the sound device below, or a test's recorder.
class SoundSink {
 public:
  virtual ~SoundSink() = default;
  // Opens the output for 16-bit mono samples at `rate` Hz. Returns an empty string, or why
  // nothing can be played.
  virtual std::string open(int rate) = 0;
  virtual bool is_open() const = 0;
  // Plays the samples; blocks until the output has taken them (about their duration, less its
  // buffer). Returns an empty string or the error.
  virtual std::string write(std::span<const int16_t> samples) = 0;
  virtual void drain() = 0;  // waits until everything written has been heard
  virtual void flush() = 0;  // drops what the output still holds
  virtual void close() = 0;
};

// The default sound output.
class AudioOut final : public SoundSink {
 public:
  AudioOut() = default;
  ~AudioOut() override;
  AudioOut(const AudioOut&) = delete;
  AudioOut& operator=(const AudioOut&) = delete;

  std::string open(int rate) override;
  bool is_open() const override { return object_ != nullptr; }
  std::string write(std::span<const int16_t> samples) override;
  void drain() override;
  void flush() override;
  void close() override;

  // Whether a sound device opens on this machine: an empty string, or why not.
  static std::string probe(int rate = 22050);

 private:
  void* object_ = nullptr;  // libpcaudio's struct audio_object
};

}  // namespace fovea::hw::speech
