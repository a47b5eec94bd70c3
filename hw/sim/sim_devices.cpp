#include "hw/sim/sim_devices.hpp"

namespace fovea::sim {

namespace {

class SimPtu final : public hw::PtuDevice {
 public:
  explicit SimPtu(std::shared_ptr<World> w) : w_(std::move(w)) {}
  void command(const PtuCmd& cmd, double t) override { w_->command_ptu(cmd, t); }
  PtuState state(double t) override { return w_->robot_at(t).ptu; }
  void stop(double t) override { w_->command_ptu({PtuCmd::Mode::velocity, 0, 0}, t); }
  fovea::PtuAxisLimits pan_limits() const override { return w_->robot().pan; }
  fovea::PtuAxisLimits tilt_limits() const override { return w_->robot().tilt; }

 private:
  std::shared_ptr<World> w_;
};

class SimBase final : public hw::BaseDevice {
 public:
  explicit SimBase(std::shared_ptr<World> w) : w_(std::move(w)) {}
  void command(const Twist& cmd, double t) override { w_->command_base(cmd, t); }
  BasePose odometry(double t) override { return w_->robot_at(t).odometry; }
  void stop(double t) override { w_->command_base({}, t); }
  fovea::BaseLimits limits() const override { return w_->robot().base; }

 private:
  std::shared_ptr<World> w_;
};

class SimLaser final : public hw::LaserDevice {
 public:
  explicit SimLaser(std::shared_ptr<World> w) : w_(std::move(w)) {}
  Scan scan(double t) override { return w_->laser_scan(w_->robot_at(t), seq_++); }
  const fovea::LaserSpec& spec() const override { return w_->robot().laser; }

 private:
  std::shared_ptr<World> w_;
  int64_t seq_ = 0;
};

}  // namespace

std::unique_ptr<hw::PtuDevice> make_sim_ptu(std::shared_ptr<World> world) {
  return std::make_unique<SimPtu>(std::move(world));
}
std::unique_ptr<hw::BaseDevice> make_sim_base(std::shared_ptr<World> world) {
  return std::make_unique<SimBase>(std::move(world));
}
std::unique_ptr<hw::LaserDevice> make_sim_laser(std::shared_ptr<World> world) {
  return std::make_unique<SimLaser>(std::move(world));
}

}  // namespace fovea::sim
