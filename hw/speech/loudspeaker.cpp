#include "hw/speech/loudspeaker.hpp"

#include <algorithm>
#include <span>
#include <vector>

namespace fovea::hw::speech {

Loudspeaker::Loudspeaker(int rate, size_t max_waiting, Done done, Unavailable unavailable,
                         std::unique_ptr<SoundSink> out)
    : rate_(rate), max_waiting_(std::max<size_t>(1, max_waiting)), done_(std::move(done)),
      unavailable_(std::move(unavailable)), out_(std::move(out)) {
  thread_ = std::thread([this] { run(); });
}

Loudspeaker::~Loudspeaker() { stop(); }

void Loudspeaker::say(Utterance u) {
  std::vector<Utterance> dropped;
  {
    std::lock_guard lock(mu_);
    if (stopping_) {
      dropped.push_back(std::move(u));
    } else {
      waiting_.push_back(std::move(u));
      while (waiting_.size() > max_waiting_) {
        dropped.push_back(std::move(waiting_.front()));
        waiting_.pop_front();
      }
    }
  }
  cv_.notify_one();
  for (const auto& d : dropped) done_(d, false, "dropped: more than " + std::to_string(max_waiting_) + " utterances waiting");
}

void Loudspeaker::request_stop() {
  {
    std::lock_guard lock(mu_);
    stopping_ = true;
  }
  cv_.notify_one();
}

void Loudspeaker::stop() {
  request_stop();
  if (thread_.joinable()) thread_.join();
}

bool Loudspeaker::open_device() {
  if (out_->is_open()) return true;
  std::string why = out_->open(rate_);
  if (why.empty()) {
    outage_ = false;
    return true;
  }
  if (!outage_) unavailable_(why);
  outage_ = true;
  return false;
}

void Loudspeaker::play(const Utterance& u) {
  // A device that appears later (a USB speaker, a sound server started after the engine) is
  // used from the next utterance on.
  if (!open_device()) {
    done_(u, false, "no audio device");
    return;
  }
  // Chunks of 0.1 s: stop() is noticed between two of them.
  const size_t chunk = static_cast<size_t>(std::max(1, rate_ / 10));
  std::span<const int16_t> all(u.pcm.samples);
  for (size_t at = 0; at < all.size(); at += chunk) {
    bool stopping = false;
    {
      std::lock_guard lock(mu_);
      stopping = stopping_;
    }
    if (stopping) {
      out_->flush();
      done_(u, false, "interrupted");
      return;
    }
    std::string error = out_->write(all.subspan(at, std::min(chunk, all.size() - at)));
    if (!error.empty()) {
      out_->close();  // reopened for the next utterance
      done_(u, false, error);
      return;
    }
  }
  out_->drain();
  done_(u, true, "");
}

void Loudspeaker::run() {
  for (;;) {
    Utterance u;
    {
      std::unique_lock lock(mu_);
      cv_.wait(lock, [&] { return stopping_ || !waiting_.empty(); });
      if (stopping_) break;
      u = std::move(waiting_.front());
      waiting_.pop_front();
    }
    play(u);
  }
  std::deque<Utterance> left;
  {
    std::lock_guard lock(mu_);
    left.swap(waiting_);
  }
  for (const auto& u : left) done_(u, false, "stopped before it was played");
  out_->close();
}

}  // namespace fovea::hw::speech
