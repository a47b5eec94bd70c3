#pragma once
// sim.camera — a camera source in the simulated world: mono or stereo, on the PTU on the base.
//
// Inputs:   ptu  (ptu_state, latest, optional)  PTU state for the capture pose
//           base (base_pose, latest, optional)  base pose (odometry) for the capture pose
// Outputs:  image (image)  BGR8 frame of the left camera (mono: the camera named by `eye`)
//           right (image)  BGR8 frame of the right camera, same wave (stereo only)
// Params:   world (string, default "sim")  registered world to render (`fovea sim` registers "sim")
//           scenario (path, default "")  scenario file to load when no such world is registered
//           mode (mono|stereo, default mono)
//           eye (left|right, default left)  mono: which camera of the pair
//           rate (number > 0, default 0)  frames per second; 0 = the scenario's camera rate
//           noise (number, default -1)  sensor noise σ in grey levels; -1 = the scenario's
//           exposure (number, default -1)  exposure (s) for motion blur; -1 = the scenario's, 0 = none
//           truth_pose (bool, default false)  stamp the simulator's true PTU/base state for an
//                  input that is unconnected or has no packet yet (else that part stays empty)
// Events:   none
//
// Like every camera source it stamps the capture pose (DESIGN §13) from its `latest` inputs before
// its first output. The image itself always shows the world as it is at the wave's stamp (the
// device truth); the stream ends at the world's duration.

#include <memory>
#include <optional>

#include "engine/node.hpp"
#include "hw/sim/renderer.hpp"
#include "hw/sim/world.hpp"

namespace fovea::sim {

class SimCamera final : public Node {
 public:
  static constexpr In<PtuState> kPtu{0};
  static constexpr In<BasePose> kBase{1};
  static constexpr Out<cv::Mat> kImage{0};
  static constexpr Out<cv::Mat> kRight{1};
  static NodeSpec spec();

  void configure(const Params& p) override;
  void process(Context& ctx) override;
  double period() const override { return 1.0 / rate_; }

 private:
  cv::Mat render_eye(int eye, const Scene& scene, const RobotState& r, int64_t seq);
  std::shared_ptr<World> world_;
  std::optional<CameraModel> left_, right_;
  Renderer renderers_[2];
  bool stereo_ = false;
  int eye_ = 0;
  double rate_ = 10, noise_ = 0, exposure_ = 0;
  bool truth_pose_ = false;
};

}  // namespace fovea::sim
