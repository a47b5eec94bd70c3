#include "operators/io/image_writer.hpp"

#include <cctype>
#include <stdexcept>

#include <opencv2/imgcodecs.hpp>

namespace fovea::ops {

namespace fs = std::filesystem;

NodeSpec ImageWriter::spec() {
  return SpecBuilder("io.image_writer", "Writes each frame to an image file named by the wave's seq.")
      .input(kImage, "image", InputMode::trigger, "frame to write", true)
      .path("path", nullptr, "file name pattern; %d, %04d stand for the wave seq (e.g. out/frame_%04d.png)");
}

std::string ImageWriter::expand(const std::string& pattern, int64_t seq) {
  std::string out;
  for (size_t i = 0; i < pattern.size(); ++i) {
    if (pattern[i] != '%') {
      out += pattern[i];
      continue;
    }
    size_t j = i + 1;
    if (j < pattern.size() && pattern[j] == '%') {
      out += '%';
      i = j;
      continue;
    }
    const bool zero = j < pattern.size() && pattern[j] == '0';
    if (zero) ++j;
    size_t width = 0;
    for (; j < pattern.size() && std::isdigit(static_cast<unsigned char>(pattern[j])); ++j)
      width = width * 10 + static_cast<size_t>(pattern[j] - '0');
    if (j >= pattern.size() || pattern[j] != 'd' || width > 20)
      throw std::invalid_argument("only %d, %Nd, %0Nd and %% may appear in \"" + pattern + "\"");
    std::string digits = std::to_string(seq < 0 ? -seq : seq);
    const std::string sign = seq < 0 ? "-" : "";
    const size_t len = sign.size() + digits.size();
    if (len < width) {
      if (zero) digits.insert(0, width - len, '0');
      else out.append(width - len, ' ');
    }
    out += sign + digits;
    i = j;
  }
  return out;
}

void ImageWriter::configure(const Params& p) {
  pattern_ = p.get<std::string>("path");
  std::string first;
  try {
    first = expand(pattern_, 0);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(std::string("io.image_writer: ") + e.what());
  }
  if (!cv::haveImageWriter(first))
    throw ConfigError("io.image_writer: OpenCV cannot write images named like " + first);
  made_dir_.clear();
  written_ = 0;
}

void ImageWriter::process(Context& ctx) {
  const cv::Mat* image = ctx.in(kImage);
  if (!image) return;
  const fs::path file = expand(pattern_, ctx.wave().seq);
  const fs::path dir = file.parent_path();
  if (!dir.empty() && dir != made_dir_) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) throw std::runtime_error("io.image_writer: cannot create folder " + dir.string() + ": " + ec.message());
    made_dir_ = dir;
  }
  bool ok = false;
  std::string why;
  try {
    ok = cv::imwrite(file.string(), *image);
  } catch (const cv::Exception& e) {
    why = std::string(": ") + e.what();
  }
  if (!ok) throw std::runtime_error("io.image_writer: cannot write " + file.string() + why);
  ++written_;
}

}  // namespace fovea::ops
