#include "hw/speech/wav.hpp"

#include <bit>
#include <cstdint>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <system_error>

namespace fovea::hw::speech {

namespace fs = std::filesystem;

namespace {

// Little-endian whatever the host: WAV fields are little-endian by definition.
void put_u16(std::string& out, uint32_t v) {
  out += static_cast<char>(v & 0xff);
  out += static_cast<char>((v >> 8) & 0xff);
}
void put_u32(std::string& out, uint32_t v) {
  put_u16(out, v & 0xffff);
  put_u16(out, v >> 16);
}

}  // namespace

void write_wav(const fs::path& file, const Pcm& pcm) {
  constexpr uint32_t kChannels = 1, kBits = 16, kBlockAlign = kChannels * kBits / 8;
  constexpr uint32_t kHeaderRest = 36;  // RIFF size counts the header after its own 8 bytes
  if (pcm.sample_rate <= 0) throw std::runtime_error("cannot write " + file.string() + ": no sample rate");
  if (pcm.samples.size() > (std::numeric_limits<uint32_t>::max() - kHeaderRest) / kBlockAlign)
    throw std::runtime_error("cannot write " + file.string() + ": too long for a WAV file (4 GiB)");
  const auto data_bytes = static_cast<uint32_t>(pcm.samples.size() * kBlockAlign);
  const auto rate = static_cast<uint32_t>(pcm.sample_rate);

  std::string bytes;
  bytes.reserve(44 + data_bytes);
  bytes += "RIFF";
  put_u32(bytes, kHeaderRest + data_bytes);
  bytes += "WAVE";
  bytes += "fmt ";
  put_u32(bytes, 16);  // size of the PCM fmt chunk
  put_u16(bytes, 1);   // format tag: PCM
  put_u16(bytes, kChannels);
  put_u32(bytes, rate);
  put_u32(bytes, rate * kBlockAlign);  // byte rate
  put_u16(bytes, kBlockAlign);
  put_u16(bytes, kBits);
  bytes += "data";
  put_u32(bytes, data_bytes);
  if constexpr (std::endian::native == std::endian::little) {
    bytes.append(reinterpret_cast<const char*>(pcm.samples.data()), data_bytes);
  } else {
    for (int16_t s : pcm.samples) put_u16(bytes, static_cast<uint16_t>(s));
  }

  std::error_code ec;
  if (file.has_parent_path()) {
    fs::create_directories(file.parent_path(), ec);
    if (ec) throw std::runtime_error("cannot create folder " + file.parent_path().string() + ": " + ec.message());
  }
  fs::path tmp = file;
  tmp += ".part";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      fs::remove(tmp, ec);
      throw std::runtime_error("cannot write " + file.string());
    }
  }
  fs::rename(tmp, file, ec);
  if (ec) {
    std::error_code ignored;
    fs::remove(tmp, ignored);
    throw std::runtime_error("cannot write " + file.string() + ": " + ec.message());
  }
}

}  // namespace fovea::hw::speech
