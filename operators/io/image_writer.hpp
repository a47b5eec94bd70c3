#pragma once
// io.image_writer — writes every frame it receives to an image file named by the wave's seq.
//
// Inputs:   image (image, trigger, optional)  the frame to write (BGR8, mono8, or what the file
//                                             format accepts: 16-bit for png/tiff, float for exr)
// Outputs:  none (sink)
// Params:   path (path, required)  file name pattern, relative to the graph file; printf-style
//                                  %d, %5d or %04d stand for the wave's seq, %% for a '%'. The
//                                  extension picks the format (png, jpg, bmp, ppm, tiff, ...).
//                                  Without a %d every wave overwrites the same file.
// Events:   none
//
// Missing parent folders are created. A pattern with another directive or an extension OpenCV
// cannot write is a configuration error; a write that fails (disk full, unsupported depth) fails
// that wave, naming the file. written() counts the files written since configure().

#include <cstdint>
#include <filesystem>
#include <string>

#include "engine/node.hpp"

namespace fovea::ops {

class ImageWriter final : public Node {
 public:
  static constexpr In<cv::Mat> kImage{0};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;

  int64_t written() const { return written_; }

  // Expands the path pattern for one seq; throws std::invalid_argument on a directive other than
  // %d / %Nd / %0Nd / %%.
  static std::string expand(const std::string& pattern, int64_t seq);

 private:
  std::string pattern_;
  std::filesystem::path made_dir_;  // last parent folder created, to skip the check per frame
  int64_t written_ = 0;
};

}  // namespace fovea::ops
