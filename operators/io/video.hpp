#pragma once
// io.video — frames from cv::VideoCapture: a video file, a camera device or a GStreamer pipeline.
//
// Inputs:   none (live source)
// Outputs:  image (image)  BGR8 frame
// Params:   uri  (string, required)  what to open:
//                  - a device index ("0", "1", ...): a camera;
//                  - a string containing '!': a GStreamer pipeline ending in appsink;
//                  - anything else: a video file or an image-sequence pattern such as
//                    "frames/f_%04d.png", relative to the graph file's folder.
//           loop (bool, default false)  files only: rewind to the first frame at the end
//           rate (number >= 0, default 0)  frames per second; 0 = as fast as the capture delivers
//                  (a camera's own rate; a file as fast as it decodes)
//           api  (auto|ffmpeg|gstreamer|v4l2, default auto)  OpenCV capture back-end
// Events:   none
//
// The source kind is `live` because cameras and pipelines are: when the graph falls behind the
// runtime drops the oldest frame. A video file read this way is a file in spirit but drops frames
// the same way; for frame-exact replay set `rate` to the file's rate or extract the frames and
// use io.image_folder. The capture is opened in configure(), so a file or device that cannot be
// opened is a configuration error. When a read fails, a file or pipeline ends the stream (a file
// with `loop` rewinds first); a camera fails that wave and is read again the next.

#include <string>

#include <opencv2/videoio.hpp>

#include "engine/node.hpp"

namespace fovea::ops {

class VideoSource final : public Node {
 public:
  static constexpr Out<cv::Mat> kImage{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;
  void finalize() override { capture_.release(); }
  double period() const override { return rate_ > 0 ? 1.0 / rate_ : 0.0; }

 private:
  enum class Kind { file, device, pipeline };
  cv::VideoCapture capture_;
  Kind kind_ = Kind::file;
  std::string name_;  // what was opened, for messages
  bool loop_ = false;
  double rate_ = 0;
};

}  // namespace fovea::ops
