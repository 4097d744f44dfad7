// The hardware boundary of the core (ros_control style read / write), ROS-free. The ROS side's
// pluginlib base class yamabico_leg::WheelDriver derives from this.
#pragma once

#include <string>
#include <vector>

namespace yamabico_leg {
namespace core {

// What the encoders report at one instant: joint angles (rad, accumulated, positive forward) and
// joint velocities (rad/s).
struct WheelReading {
  double time = 0.0;
  double left_angle = 0.0;
  double right_angle = 0.0;
  double left_velocity = 0.0;
  double right_velocity = 0.0;
};

// One piece of the commanded profile: from `start` for `duration` seconds each wheel's velocity
// changes linearly (uniform acceleration, paper 2.2.1 (4)). Joint units: rad/s, rad/s^2.
struct WheelSegment {
  double start = 0.0;
  double duration = 0.0;
  double left_velocity = 0.0;
  double right_velocity = 0.0;
  double left_acceleration = 0.0;
  double right_acceleration = 0.0;

  double end() const { return start + duration; }
  double leftVelocityAt(double t) const { return left_velocity + left_acceleration * (t - start); }
  double rightVelocityAt(double t) const {
    return right_velocity + right_acceleration * (t - start);
  }
};

// The set-points for one control period: the velocities to hold at its end, and the exact
// profile inside it (contiguous segments covering the period) for drivers that can follow it.
struct WheelCommand {
  double left_velocity = 0.0;
  double right_velocity = 0.0;
  std::vector<WheelSegment> profile;
};

class WheelInterface {
 public:
  virtual ~WheelInterface() = default;
  // Encoder state at `time` (seconds, the caller's clock). False and `error` on a fault.
  virtual bool read(double time, WheelReading* reading, std::string* error) = 0;
  // Set-points from now on. False and `error` on a fault.
  virtual bool write(const WheelCommand& command, std::string* error) = 0;
};

}  // namespace core
}  // namespace yamabico_leg
