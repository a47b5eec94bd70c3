#pragma once
// io.image_folder — plays the images of a folder as a file source, one wave per image.
//
// Inputs:   none (file source: never drops a frame)
// Outputs:  image (image)  the frame: BGR8 (color), mono8 (gray) or as stored (unchanged: may be
//                          BGRA or 16-bit)
//           file  (text)   the image's file name without its folder, e.g. "frame_0001.png"
// Params:   path  (path, required)  folder to read; relative to the graph file
//           loop  (bool, default false)  start again after the last image instead of ending
//           rate  (number >= 0, default 0)  frames per second; 0 = as fast as the graph takes them
//           color (color|gray|unchanged, default color)  how images are decoded
// Events:   none
//
// The folder's .png, .jpg, .jpeg, .bmp and .ppm files (extension in any case) are read in file-name
// order, listed once in configure(). A folder that is missing or holds no images is a
// configuration error; a file that cannot be decoded fails that wave only (the next wave reads the
// next file). After the last image the stream ends, unless `loop` is set.

#include <filesystem>
#include <vector>

#include "engine/node.hpp"

namespace fovea::ops {

class ImageFolder final : public Node {
 public:
  static constexpr Out<cv::Mat> kImage{0};
  static constexpr Out<Text> kFile{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;
  double period() const override { return rate_ > 0 ? 1.0 / rate_ : 0.0; }

  const std::vector<std::filesystem::path>& files() const { return files_; }

 private:
  std::vector<std::filesystem::path> files_;
  size_t next_ = 0;
  bool loop_ = false;
  double rate_ = 0;
  int read_flags_ = 0;
};

}  // namespace fovea::ops
