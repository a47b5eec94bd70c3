#pragma once
// Device interfaces (DESIGN §11): one per device, command in, state out, on the engine clock's
// time. The hw.ptu, hw.base and hw.laser nodes talk to these; back-ends are `sim` (always
// available, hw/sim/) and real protocols where one is public.

#include <memory>
#include <string>
#include <vector>

#include "engine/types.hpp"
#include "robot/robot_description.hpp"

namespace fovea::hw {

// Something a device reported on its own or a back-end noticed: an axis-limit hit, a protocol
// error, a reply that never came. The device node publishes each as an engine event with this
// name (`ptu.limit`, `ptu.error`, `ptu.timeout`, ...) and payload; the node never blocks on it.
struct DeviceEvent {
  std::string name;
  json payload = json::object();
};

class PtuDevice {
 public:
  virtual ~PtuDevice() = default;
  virtual void command(const PtuCmd& cmd, double t) = 0;
  virtual PtuState state(double t) = 0;
  virtual void stop(double t) = 0;  // hold the current position
  virtual PtuAxisLimits pan_limits() const = 0;
  virtual PtuAxisLimits tilt_limits() const = 0;
  // Events since the last call, oldest first (taken out once).
  virtual std::vector<DeviceEvent> take_events() { return {}; }
};

class BaseDevice {
 public:
  virtual ~BaseDevice() = default;
  virtual void command(const Twist& cmd, double t) = 0;
  virtual BasePose odometry(double t) = 0;
  virtual void stop(double t) = 0;  // v = w = 0 under the deceleration limits
  virtual BaseLimits limits() const = 0;
  virtual std::vector<DeviceEvent> take_events() { return {}; }
};

class LaserDevice {
 public:
  virtual ~LaserDevice() = default;
  virtual Scan scan(double t) = 0;
  virtual const LaserSpec& spec() const = 0;
};

}  // namespace fovea::hw
