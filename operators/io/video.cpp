#include "operators/io/video.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

namespace fovea::ops {

namespace {

bool is_device_index(const std::string& uri) {
  return !uri.empty() && uri.size() < 6 &&
         std::all_of(uri.begin(), uri.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
}

int capture_api(const std::string& api) {
  if (api == "ffmpeg") return cv::CAP_FFMPEG;
  if (api == "gstreamer") return cv::CAP_GSTREAMER;
  if (api == "v4l2") return cv::CAP_V4L2;
  return cv::CAP_ANY;
}

}  // namespace

NodeSpec VideoSource::spec() {
  return SpecBuilder("io.video", "Frames from a video file, a camera device or a GStreamer pipeline (OpenCV).")
      .source(SourceKind::live)
      .output(kImage, "image", "BGR8 frame")
      .text("uri", nullptr, "video file (relative to the graph file), device index (\"0\") or GStreamer pipeline")
      .flag("loop", false, "video files: rewind at the end instead of ending the stream")
      .number("rate", 0.0, 0.0, std::nullopt, "frames per second; 0 = as fast as the capture delivers")
      .choice("api", "auto", {"auto", "ffmpeg", "gstreamer", "v4l2"}, "OpenCV capture back-end");
}

void VideoSource::configure(const Params& p) {
  const auto uri = p.get<std::string>("uri");
  const int api = capture_api(p.get<std::string>("api"));
  loop_ = p.get<bool>("loop");
  rate_ = p.get<double>("rate");
  capture_.release();
  bool opened = false;
  try {
    if (is_device_index(uri)) {
      kind_ = Kind::device;
      name_ = "device " + uri;
      opened = capture_.open(std::stoi(uri), api);
    } else if (uri.find('!') != std::string::npos) {
      kind_ = Kind::pipeline;
      name_ = "pipeline '" + uri + "'";
      opened = capture_.open(uri, api == cv::CAP_ANY ? cv::CAP_GSTREAMER : api);
    } else {
      kind_ = Kind::file;
      std::filesystem::path file(uri);
      if (file.is_relative()) file = env().graph_dir / file;
      name_ = file.lexically_normal().string();
      const bool sequence = uri.find('%') != std::string::npos;  // an image sequence, e.g. f_%04d.png
      if (!sequence && !std::filesystem::is_regular_file(file))
        throw ConfigError("io.video: no such video file " + name_);
      opened = capture_.open(name_, api);
    }
  } catch (const cv::Exception& e) {
    throw ConfigError("io.video: cannot open " + name_ + ": " + e.what());
  }
  if (!opened) throw ConfigError("io.video: cannot open " + name_);
}

void VideoSource::process(Context& ctx) {
  cv::Mat frame;
  bool ok = capture_.read(frame) && !frame.empty();
  if (!ok && kind_ == Kind::file && loop_ && capture_.set(cv::CAP_PROP_POS_FRAMES, 0))
    ok = capture_.read(frame) && !frame.empty();
  if (!ok) {
    if (kind_ == Kind::device) throw std::runtime_error("io.video: cannot read a frame from " + name_);
    ctx.end_of_stream();
    return;
  }
  ctx.out(kImage, std::move(frame));
}

}  // namespace fovea::ops
