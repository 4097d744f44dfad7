// Ideal encoders in closed form: the joint angles are the exact integral of the written profile
// (the kinematic simulator's ideal model without its ground-truth quadrature). The base of
// LegEngine::predictPath, and the engine-only driver of the tick benchmarks.
#pragma once

#include <algorithm>
#include <string>

#include "yamabico_leg/core/wheel_interface.h"
#include "yamabico_leg/core/wheel_profile.h"

namespace yamabico_leg {
namespace core {

class IdealEncoders : public WheelInterface {
 public:
  IdealEncoders(double time = 0.0, double left_velocity = 0.0, double right_velocity = 0.0)
      : time_(time), left_velocity_(left_velocity), right_velocity_(right_velocity) {}
  bool read(double time, WheelReading* reading, std::string*) override {
    while (time_ < time) {
      // Before the profile the velocity in force (the one at the write) is held.
      const WheelSetpoint setpoint =
          setpointFrom(command_.profile, time_, {left_velocity_, right_velocity_},
                       {command_.left_velocity, command_.right_velocity});
      const double until = std::min(setpoint.until, time);
      const double d = until - time_;
      left_angle_ += d * (setpoint.left + 0.5 * setpoint.left_acceleration * d);
      right_angle_ += d * (setpoint.right + 0.5 * setpoint.right_acceleration * d);
      left_velocity_ = setpoint.left + setpoint.left_acceleration * d;
      right_velocity_ = setpoint.right + setpoint.right_acceleration * d;
      time_ = until;
    }
    *reading = WheelReading{time_, left_angle_, right_angle_, left_velocity_, right_velocity_};
    return true;
  }
  bool write(const WheelCommand& command, std::string*) override {
    command_ = command;
    return true;
  }

 private:
  double time_;
  double left_angle_ = 0.0, right_angle_ = 0.0;
  double left_velocity_, right_velocity_;
  WheelCommand command_;
};

}  // namespace core
}  // namespace yamabico_leg
