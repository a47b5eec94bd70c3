#include "hw/speech/speech_node.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <regex>
#include <stdexcept>

#include "hw/speech/wav.hpp"

namespace fovea::hw {

namespace {

bool blank(const std::string& s) {
  return std::all_of(s.begin(), s.end(), [](unsigned char c) { return std::isspace(c) != 0; });
}

speech::VoiceSettings settings_from(const Params& p) {
  speech::VoiceSettings s;
  s.voice = p.get<std::string>("voice");
  s.rate = p.get<int>("rate");
  s.pitch = p.get<int>("pitch");
  return s;
}

bool ends_with_wav(const std::string& path) {
  if (path.size() < 4) return false;
  std::string ext = path.substr(path.size() - 4);
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".wav";
}

}  // namespace

NodeSpec Speech::spec() {
  return SpecBuilder("hw.speech",
                     "the robot's voice (espeak-ng: WAV files or the sound device) and a stand-in for its ears")
      .standby()  // the robot's voice waits in the base for `say`; its ears hear `heard` updates
      .input(kText, "text", InputMode::trigger, "a sentence to say", true)
      .input(kHeard, "heard", InputMode::trigger, "a sentence a person said; each packet becomes speech.heard", true)
      .choice("output", "audio", {"wav", "audio", "none"}, "WAV files, the default sound device, or events only")
      .path("path", "", "wav: file name pattern; %d, %03d stand for the utterance number (e.g. ${out}/speech_%03d.wav)")
      .text("voice", "en", "espeak-ng voice or language (espeak-ng --voices): en-us, de, en+f3, ...", true)
      .integer("rate", 175, 80, 450, "words per minute", true)
      .integer("pitch", 50, 0, 100, "pitch, 50 = the voice's own", true)
      .path("data", "", "espeak-ng data folder; empty = $ESPEAK_DATA_PATH or the installed espeak-ng-data")
      .integer("queue", 8, 1, 100, "audio: sentences waiting behind the one playing before the oldest is dropped")
      .text("heard", "", "control stand-in for recognition: each change to a non-empty value publishes speech.heard",
            true)
      .event("speech.said", {"text", "duration", "output", "file", "played", "reason"},
             "a sentence was said: duration (s); wav: the file; audio: whether it was heard to the end, and why not")
      .event("speech.heard", {"text", "from"}, "a person said this to the robot (from: input or control)")
      .event("speech.audio_unavailable", {"message"}, "audio: the sound device cannot be opened (once per outage)");
}

std::string Speech::utterance_file(const std::string& pattern, int64_t n) {
  static const std::regex directive(R"(%(%|(0?)([0-9]{0,2})d)?)");
  std::string out;
  auto tail = pattern.cbegin();
  for (std::sregex_iterator it(pattern.begin(), pattern.end(), directive), end; it != end; ++it) {
    const std::smatch& m = *it;
    out.append(tail, m[0].first);
    tail = m[0].second;
    if (!m[1].matched) throw std::invalid_argument("only %d, %Nd, %0Nd and %% may appear in \"" + pattern + "\"");
    if (m[1] == "%") {
      out += '%';
      continue;
    }
    const int width = m[3].length() > 0 ? std::stoi(m[3].str()) : 0;
    char digits[48];
    std::snprintf(digits, sizeof digits, m[2].length() > 0 ? "%0*lld" : "%*lld", width, static_cast<long long>(n));
    out += digits;
  }
  out.append(tail, pattern.cend());
  return out;
}

Speech::~Speech() { deactivate(); }

void Speech::configure(const Params& p) {
  deactivate();
  const std::string out = p.get<std::string>("output");
  output_ = out == "wav" ? Output::wav : out == "none" ? Output::none : Output::audio;
  pattern_ = p.get<std::string>("path");
  if (output_ == Output::wav) {
    if (pattern_.empty())
      throw ConfigError("hw.speech: output wav needs a path pattern, e.g. \"${out}/speech_%03d.wav\"");
    try {
      utterance_file(pattern_, 0);
    } catch (const std::invalid_argument& e) {
      throw ConfigError(std::string("hw.speech: path: ") + e.what());
    }
    if (!ends_with_wav(pattern_)) throw ConfigError("hw.speech: path \"" + pattern_ + "\" must end in .wav");
  }
  queue_ = p.get<size_t>("queue");
  try {
    voice_ = &speech::Voice::instance(p.get<std::string>("data"));
    settings_ = settings_from(p);
    voice_->check(settings_);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("hw.speech: ") + e.what());
  }
  heard_ = p.get<std::string>("heard");  // what was heard before the node ran is not news
  said_ = 0;
}

void Speech::update(const Params& p) {
  speech::VoiceSettings s = settings_from(p);
  try {
    voice_->check(s);
  } catch (const ConfigError& e) {
    throw ConfigError(std::string("hw.speech: ") + e.what());
  }
  settings_ = s;
  std::string heard = p.get<std::string>("heard");
  if (heard == heard_) return;
  heard_ = std::move(heard);
  if (!blank(heard_)) publish("speech.heard", {{"text", heard_}, {"from", "control"}}, 0, last_epoch_);
}

void Speech::activate() {
  if (output_ != Output::audio || loudspeaker_) return;
  loudspeaker_ = std::make_unique<speech::Loudspeaker>(
      voice_->sample_rate(), queue_,
      [this](const speech::Utterance& u, bool played, const std::string& reason) {
        json said = {{"text", u.text}, {"duration", u.pcm.duration()}, {"output", "audio"}, {"played", played}};
        if (!played) said["reason"] = reason;
        publish("speech.said", std::move(said), u.seq, u.epoch);
      },
      [this](const std::string& why) {
        spdlog::warn("{}: speech is not played: {}", id(), why);
        publish("speech.audio_unavailable", {{"message", why}}, 0, last_epoch_);
      });
}

void Speech::deactivate() {
  if (!loudspeaker_) return;
  loudspeaker_->stop();  // reports what it cut or had waiting
  loudspeaker_.reset();
}

void Speech::finalize() { deactivate(); }

void Speech::publish(std::string name, json payload, int64_t seq, uint64_t epoch) {
  if (!env().bus) return;
  Event e;
  e.name = std::move(name);
  e.node = id();
  e.seq = seq;
  e.epoch = epoch;
  e.stamp = env().clock ? env().clock->now() : 0;
  e.payload = std::move(payload);
  env().bus->publish(e);
}

void Speech::process(Context& ctx) {
  last_epoch_ = ctx.wave().epoch;
  if (const Text* h = ctx.in(kHeard); h && !blank(h->text))
    ctx.emit("speech.heard", {{"text", h->text}, {"from", "input"}});
  const Text* t = ctx.in(kText);
  if (!t || blank(t->text)) return;
  speech::Pcm pcm = voice_->synthesize(t->text, settings_);
  const int64_t n = said_++;
  switch (output_) {
    case Output::wav: {
      const std::string file = utterance_file(pattern_, n);
      speech::write_wav(file, pcm);
      ctx.emit("speech.said", {{"text", t->text}, {"duration", pcm.duration()}, {"output", "wav"}, {"file", file}});
      break;
    }
    case Output::none:
      ctx.emit("speech.said", {{"text", t->text}, {"duration", pcm.duration()}, {"output", "none"}});
      break;
    case Output::audio:
      if (!loudspeaker_) throw std::logic_error("hw.speech: process() before activate()");
      loudspeaker_->say({t->text, std::move(pcm), ctx.wave().seq, ctx.wave().epoch});
      break;
  }
}

}  // namespace fovea::hw
