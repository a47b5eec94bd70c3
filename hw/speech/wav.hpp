#pragma once
// WAV files of what the robot said: RIFF/WAVE, PCM, 16-bit little-endian, mono, at the sample rate
// espeak-ng reports — the canonical 44-byte header every audio tool reads.

#include <filesystem>

#include "hw/speech/voice.hpp"

namespace fovea::hw::speech {

// Writes `pcm` to `file`, creating missing parent folders. The bytes go to a temporary file next
// to it that is then renamed, so a reader never sees half a file. Throws std::runtime_error
// naming the file.
void write_wav(const std::filesystem::path& file, const Pcm& pcm);

}  // namespace fovea::hw::speech
