#include "hw/speech/voice.hpp"

#include <espeak-ng/espeak_ng.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <system_error>

#include "engine/node.hpp"

namespace fovea::hw::speech {

namespace fs = std::filesystem;

namespace {

constexpr int kMinRate = 80, kMaxRate = 450;  // espeak-ng clamps to these words per minute

// espeak-ng's full message, with the file it could not read, which it only prints to a FILE*.
std::string status_text(espeak_ng_STATUS status, espeak_ng_ERROR_CONTEXT context = nullptr) {
  char* buf = nullptr;
  size_t len = 0;
  std::string text;
  if (std::FILE* f = open_memstream(&buf, &len)) {
    espeak_ng_PrintStatusCodeMessage(status, f, context);
    std::fclose(f);
    text.assign(buf, len);
    std::free(buf);
  } else {
    char msg[512];
    espeak_ng_GetStatusCodeMessage(status, msg, sizeof msg);
    text = msg;
  }
  while (!text.empty() && (text.back() == '\n' || text.back() == '.' || text.back() == ' ')) text.pop_back();
  return text;
}

// The sample callback: espeak-ng passes the Synthesize call's user data in every event record,
// the list's terminator included, so the samples go straight to that call's buffer.
int collect_samples(short* wav, int count, espeak_EVENT* events) {
  if (!wav || count <= 0 || !events || !events->user_data) return 0;
  auto* out = static_cast<std::vector<int16_t>*>(events->user_data);
  out->insert(out->end(), wav, wav + count);
  return 0;  // 0 = go on
}

bool same_data_dir(const fs::path& asked, const fs::path& loaded) {
  std::error_code ec;
  return fs::equivalent(asked, loaded, ec) || fs::equivalent(asked / "espeak-ng-data", loaded, ec);
}

}  // namespace

double Pcm::duration() const {
  return sample_rate > 0 ? static_cast<double>(samples.size()) / sample_rate : 0.0;
}

Voice& Voice::instance(const fs::path& data_dir) {
  static std::mutex init_mu;
  // Never destroyed: espeak-ng's globals live until the process ends, and a node's thread may
  // still speak while static destructors run.
  static Voice* voice = nullptr;
  // espeak-ng silently falls back to its default when the folder it is given has no data: check.
  if (!data_dir.empty() && !fs::exists(data_dir / "phontab") && !fs::exists(data_dir / "espeak-ng-data" / "phontab"))
    throw ConfigError("no espeak-ng data in " + data_dir.string() + " (no phontab there or in " +
                      (data_dir / "espeak-ng-data").string() + ")");
  std::lock_guard lock(init_mu);
  if (voice) {
    if (!data_dir.empty() && !same_data_dir(data_dir, voice->data_dir_))
      throw ConfigError("espeak-ng already speaks with the data in " + voice->data_dir_.string() +
                        " in this process and holds one data folder at a time; " + data_dir.string() +
                        " cannot be used as well");
    return *voice;
  }
  espeak_ng_InitializePath(data_dir.empty() ? nullptr : data_dir.c_str());
  // Note: espeak_ng_Initialize sets the process's LC_CTYPE to a UTF-8 locale; its text
  // analysis needs the wide-character classes.
  espeak_ng_ERROR_CONTEXT context = nullptr;
  espeak_ng_STATUS status = espeak_ng_Initialize(&context);
  if (status != ENS_OK) {
    std::string why = status_text(status, context);
    espeak_ng_ClearErrorContext(&context);
    throw ConfigError("espeak-ng cannot load its data: " + why +
                      " (install espeak-ng-data, or name a data folder with ESPEAK_DATA_PATH)");
  }
  status = espeak_ng_InitializeOutput(ENOUTPUT_MODE_SYNCHRONOUS, 0, nullptr);
  if (status != ENS_OK) throw ConfigError("espeak-ng cannot set up its output: " + status_text(status));
  espeak_SetSynthCallback(collect_samples);
  const char* loaded = nullptr;
  espeak_Info(&loaded);
  auto* v = new Voice();
  v->data_dir_ = loaded ? fs::path(loaded) : data_dir;
  v->sample_rate_ = espeak_ng_GetSampleRate();
  voice = v;
  return *voice;
}

void Voice::select_locked(const VoiceSettings& s) {
  if (s.rate < kMinRate || s.rate > kMaxRate)
    throw ConfigError("speech rate " + std::to_string(s.rate) + " words per minute is outside espeak-ng's " +
                      std::to_string(kMinRate) + "…" + std::to_string(kMaxRate));
  if (s.pitch < 0 || s.pitch > 100) throw ConfigError("pitch " + std::to_string(s.pitch) + " is outside 0…100");
  if (s.voice != current_voice_) {
    current_voice_.clear();
    espeak_ng_STATUS status = espeak_ng_SetVoiceByName(s.voice.c_str());
    if (status == ENS_VOICE_NOT_FOUND)
      throw ConfigError("espeak-ng has no voice \"" + s.voice + "\" (`espeak-ng --voices` lists them)");
    if (status != ENS_OK) throw ConfigError("espeak-ng cannot load voice \"" + s.voice + "\": " + status_text(status));
    current_voice_ = s.voice;
  }
  // Loading a voice resets the speech parameters: set them every time.
  espeak_ng_SetParameter(espeakRATE, s.rate, 0);
  espeak_ng_SetParameter(espeakPITCH, s.pitch, 0);
}

void Voice::check(const VoiceSettings& s) {
  std::lock_guard lock(mu_);
  select_locked(s);
}

Pcm Voice::synthesize(std::string_view text, const VoiceSettings& s) {
  std::lock_guard lock(mu_);
  select_locked(s);
  Pcm pcm;
  pcm.sample_rate = espeak_ng_GetSampleRate();  // an mbrola voice has its own
  const std::string z(text);  // espeak-ng reads up to the terminating NUL
  unsigned int id = 0;
  espeak_ng_STATUS status =
      espeak_ng_Synthesize(z.c_str(), z.size() + 1, 0, POS_CHARACTER, 0, espeakCHARS_UTF8, &id, &pcm.samples);
  if (status != ENS_OK) throw std::runtime_error("espeak-ng cannot say \"" + z + "\": " + status_text(status));
  return pcm;
}

}  // namespace fovea::hw::speech
