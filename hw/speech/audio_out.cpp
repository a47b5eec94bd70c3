#include "hw/speech/audio_out.hpp"

#include <dlfcn.h>

namespace fovea::hw::speech {

namespace {

// libpcaudio's public API (pcaudiolib/audio.h, stable since 1.0). Its format enum is a C enum,
// passed as an int; S16LE is its third value.
constexpr int kFormatS16LE = 2;

struct PcAudio {
  std::string missing;  // why the library cannot be used; empty when it can
  void* (*create)(const char* device, const char* application, const char* description) = nullptr;
  int (*open)(void* object, int format, uint32_t rate, uint8_t channels) = nullptr;
  void (*close)(void* object) = nullptr;
  void (*destroy)(void* object) = nullptr;
  int (*write)(void* object, const void* data, size_t bytes) = nullptr;
  int (*drain)(void* object) = nullptr;
  int (*flush)(void* object) = nullptr;
  const char* (*strerror)(void* object, int error) = nullptr;
};

// ALSA prints a dozen lines of its own to stderr for every failed open of a missing card; open()
// says it in one sentence instead. Its handler is process-wide, and pcaudio is ALSA's only user
// in the engine.
void quiet_alsa(const char*, int, const char*, int, const char*, ...) {}

void silence_alsa() {
  void* alsa = dlopen("libasound.so.2", RTLD_NOW | RTLD_NOLOAD);  // loaded with pcaudio, if at all
  if (!alsa) return;
  using Handler = void (*)(const char*, int, const char*, int, const char*, ...);
  if (auto set = reinterpret_cast<int (*)(Handler)>(dlsym(alsa, "snd_lib_error_set_handler"))) set(quiet_alsa);
  dlclose(alsa);  // drops the reference NOLOAD took; pcaudio keeps the library loaded
}

template <class F>
void bind(void* lib, const char* name, F& fn, std::string& missing) {
  fn = reinterpret_cast<F>(dlsym(lib, name));
  if (!fn && missing.empty()) missing = std::string("libpcaudio.so.0 has no ") + name;
}

const PcAudio& pcaudio() {
  static const PcAudio api = [] {
    PcAudio a;
    void* lib = dlopen("libpcaudio.so.0", RTLD_NOW | RTLD_LOCAL);  // kept loaded for the process
    if (!lib) {
      const char* why = dlerror();
      a.missing = std::string("cannot load libpcaudio.so.0 (Debian package libpcaudio0): ") + (why ? why : "");
      return a;
    }
    bind(lib, "create_audio_device_object", a.create, a.missing);
    bind(lib, "audio_object_open", a.open, a.missing);
    bind(lib, "audio_object_close", a.close, a.missing);
    bind(lib, "audio_object_destroy", a.destroy, a.missing);
    bind(lib, "audio_object_write", a.write, a.missing);
    bind(lib, "audio_object_drain", a.drain, a.missing);
    bind(lib, "audio_object_flush", a.flush, a.missing);
    bind(lib, "audio_object_strerror", a.strerror, a.missing);
    silence_alsa();
    return a;
  }();
  return api;
}

std::string error_text(const PcAudio& a, void* object, int error) {
  const char* text = a.strerror(object, error);
  return text ? text : "error " + std::to_string(error);
}

}  // namespace

AudioOut::~AudioOut() { close(); }

std::string AudioOut::open(int rate) {
  close();
  const PcAudio& a = pcaudio();
  if (!a.missing.empty()) return a.missing;
  void* object = a.create(nullptr, "fovea", "robot speech");
  if (!object) return "no audio device (neither PulseAudio, ALSA nor OSS answered)";
  int error = a.open(object, kFormatS16LE, static_cast<uint32_t>(rate), 1);
  if (error != 0) {
    std::string why = "no audio device: the default sound output does not open (" + error_text(a, object, error) + ")";
    a.destroy(object);
    return why;
  }
  object_ = object;
  return {};
}

std::string AudioOut::write(std::span<const int16_t> samples) {
  if (!object_) return "the audio device is not open";
  const PcAudio& a = pcaudio();
  int error = a.write(object_, samples.data(), samples.size_bytes());
  return error == 0 ? std::string() : "audio write failed: " + error_text(a, object_, error);
}

void AudioOut::drain() {
  if (object_) pcaudio().drain(object_);
}

void AudioOut::flush() {
  if (object_) pcaudio().flush(object_);
}

void AudioOut::close() {
  if (!object_) return;
  const PcAudio& a = pcaudio();
  a.close(object_);
  a.destroy(object_);
  object_ = nullptr;
}

std::string AudioOut::probe(int rate) {
  AudioOut out;
  return out.open(rate);
}

}  // namespace fovea::hw::speech
