#include "operators/io/image_folder.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <string_view>

#include <opencv2/imgcodecs.hpp>

namespace fovea::ops {

namespace fs = std::filesystem;

namespace {

bool is_image_file(const fs::path& p) {
  static constexpr std::array<std::string_view, 5> kExtensions{".png", ".jpg", ".jpeg", ".bmp", ".ppm"};
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(kExtensions.begin(), kExtensions.end(), ext) != kExtensions.end();
}

int read_flags(const std::string& color) {
  if (color == "gray") return cv::IMREAD_GRAYSCALE;
  if (color == "unchanged") return cv::IMREAD_UNCHANGED;
  return cv::IMREAD_COLOR;
}

}  // namespace

NodeSpec ImageFolder::spec() {
  return SpecBuilder("io.image_folder", "Plays the png/jpg/bmp/ppm images of a folder in file-name order.")
      .source(SourceKind::file)
      .output(kImage, "image", "the decoded frame")
      .output(kFile, "file", "file name of the frame, without its folder")
      .path("path", nullptr, "folder holding the images")
      .flag("loop", false, "start again after the last image instead of ending the stream")
      .number("rate", 0.0, 0.0, std::nullopt, "frames per second; 0 = as fast as the graph takes them")
      .choice("color", "color", {"color", "gray", "unchanged"},
              "decode to BGR8 (color), mono8 (gray) or as stored (unchanged)");
}

void ImageFolder::configure(const Params& p) {
  const fs::path dir = p.get<std::string>("path");
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw ConfigError("io.image_folder: no such folder " + dir.string());
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(dir, ec))
    if (entry.is_regular_file(ec) && is_image_file(entry.path())) files.push_back(entry.path());
  if (ec) throw ConfigError("io.image_folder: cannot list " + dir.string() + ": " + ec.message());
  if (files.empty()) throw ConfigError("io.image_folder: no png/jpg/bmp/ppm images in " + dir.string());
  std::sort(files.begin(), files.end(),
            [](const fs::path& a, const fs::path& b) { return a.filename().string() < b.filename().string(); });
  files_ = std::move(files);
  next_ = 0;
  loop_ = p.get<bool>("loop");
  rate_ = p.get<double>("rate");
  read_flags_ = read_flags(p.get<std::string>("color"));
}

void ImageFolder::process(Context& ctx) {
  if (next_ == files_.size()) {
    if (!loop_) {
      ctx.end_of_stream();
      return;
    }
    next_ = 0;
  }
  const fs::path& file = files_[next_++];  // advance first: a bad file fails one wave only
  cv::Mat image = cv::imread(file.string(), read_flags_);
  if (image.empty()) throw std::runtime_error("io.image_folder: cannot read image " + file.string());
  ctx.out(kImage, std::move(image));
  ctx.out(kFile, Text{file.filename().string()});
}

}  // namespace fovea::ops
