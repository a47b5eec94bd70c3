#pragma once
// The robot's loudspeaker: plays utterances one after another on a thread of its own, so the
// graph never waits for a sentence to be heard (saying one lasts seconds, synthesising it takes
// milliseconds). Every utterance handed to say() is reported exactly once: played to the end, or
// not, and why not (no device, dropped from a full queue, cut by stop()).

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "hw/speech/audio_out.hpp"
#include "hw/speech/voice.hpp"

namespace fovea::hw::speech {

struct Utterance {
  std::string text;
  Pcm pcm;
  int64_t seq = 0;     // the wave that asked for it
  uint64_t epoch = 0;
};

class Loudspeaker {
 public:
  // Called once per utterance, on the loudspeaker's thread (for one dropped from a full queue,
  // on the thread of say()), and once per outage: the device cannot be opened; reported again
  // only after it has worked in between.
  using Done = std::function<void(const Utterance& u, bool played, const std::string& reason)>;
  using Unavailable = std::function<void(const std::string& why)>;

  // Plays `rate` Hz samples; the device is opened for the first utterance. At most
  // `max_waiting` utterances wait behind the one playing; beyond that the oldest waiting one is
  // dropped.
  Loudspeaker(int rate, size_t max_waiting, Done done, Unavailable unavailable,
              std::unique_ptr<SoundSink> out = std::make_unique<AudioOut>());
  ~Loudspeaker();  // stop()
  Loudspeaker(const Loudspeaker&) = delete;
  Loudspeaker& operator=(const Loudspeaker&) = delete;

  void say(Utterance u);  // never blocks on the device
  // Cuts the utterance playing (within a chunk, 0.1 s), reports it and the waiting ones as not
  // played, and joins the thread. Idempotent.
  void stop();
  void request_stop();  // the same without waiting for the thread

 private:
  void run();
  bool open_device();  // reports an outage once
  void play(const Utterance& u);
  const int rate_;
  const size_t max_waiting_;
  Done done_;
  Unavailable unavailable_;
  std::unique_ptr<SoundSink> out_;  // used on the thread only
  bool outage_ = false;
  std::mutex mu_;
  std::condition_variable cv_;
  std::deque<Utterance> waiting_;
  bool stopping_ = false;
  std::thread thread_;
};

}  // namespace fovea::hw::speech
