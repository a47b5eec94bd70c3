// example.invert — an out-of-tree operator: inverts every pixel of a frame.
//
// Inputs:   image (image, trigger)  frame of any depth and channel count
// Outputs:  image (image)           the frame with every bit flipped (255 - v for 8-bit)
// Params:   none
// Events:   none
//
// Built as a plugin against the installed fovea package (tests/package/plugin/CMakeLists.txt);
// `fovea run --plugin` calls the exported fovea_register_operators.

#include <opencv2/core.hpp>

#include "engine/node.hpp"
#include "engine/registry.hpp"

namespace {

class Invert final : public fovea::Node {
 public:
  static constexpr fovea::In<cv::Mat> kImage{0};
  static constexpr fovea::Out<cv::Mat> kOut{0};

  static fovea::NodeSpec spec() {
    return fovea::SpecBuilder("example.invert", "Inverts every pixel of a frame (out-of-tree plugin example).")
        .input(kImage, "image", fovea::InputMode::trigger, "frame to invert")
        .output(kOut, "image", "inverted frame");
  }

  void process(fovea::Context& ctx) override {
    const cv::Mat* in = ctx.in(kImage);
    if (!in) return;
    cv::Mat out;
    cv::bitwise_not(*in, out);
    ctx.out(kOut, std::move(out));
  }
};

}  // namespace

extern "C" void fovea_register_operators(fovea::Registry& r) { r.add<Invert>(); }

static_assert(std::is_same_v<decltype(&fovea_register_operators), fovea::PluginRegisterFn>,
              "the plugin entry point must match fovea::PluginRegisterFn");
