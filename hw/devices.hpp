#pragma once
// Device interfaces (DESIGN §11): one per device, command in, state out, on the engine clock's
// time. The hw.ptu, hw.base and hw.laser nodes talk to these; back-ends are `sim` (always
// available, hw/sim/) and real protocols where one is public.

#include <memory>
#include <string>

#include "engine/types.hpp"
#include "hw/robot_description.hpp"

namespace fovea::hw {

class PtuDevice {
 public:
  virtual ~PtuDevice() = default;
  virtual void command(const PtuCmd& cmd, double t) = 0;
  virtual PtuState state(double t) = 0;
  virtual void stop(double t) = 0;  // hold the current position
  virtual PtuAxisLimits pan_limits() const = 0;
  virtual PtuAxisLimits tilt_limits() const = 0;
};

class BaseDevice {
 public:
  virtual ~BaseDevice() = default;
  virtual void command(const Twist& cmd, double t) = 0;
  virtual BasePose odometry(double t) = 0;
  virtual void stop(double t) = 0;  // v = w = 0 under the deceleration limits
  virtual BaseLimits limits() const = 0;
};

class LaserDevice {
 public:
  virtual ~LaserDevice() = default;
  virtual Scan scan(double t) = 0;
  virtual const LaserSpec& spec() const = 0;
};

}  // namespace fovea::hw
