// Ideal encoders in closed form: the joint angles are the exact integral of the written profile
// (the kinematic simulator's ideal model without its ground-truth quadrature). The base of
// LegEngine::predictPath, and the engine-only driver of the tick benchmarks.
#pragma once

#include <algorithm>
#include <string>

#include "yamabico_leg/core/wheel_interface.h"

namespace yamabico_leg {
namespace core {

class IdealEncoders : public WheelInterface {
 public:
  IdealEncoders(double time = 0.0, double left_velocity = 0.0, double right_velocity = 0.0)
      : time_(time), left_velocity_(left_velocity), right_velocity_(right_velocity) {}
  bool read(double time, WheelReading* reading, std::string*) override {
    while (time_ < time) {
      double left = command_.left_velocity, right = command_.right_velocity;
      double la = 0.0, ra = 0.0, until = time;
      for (const WheelSegment& seg : command_.profile) {
        if (seg.duration <= 0.0) continue;
        if (time_ < seg.start) {
          until = std::min(until, seg.start);
          left = left_velocity_;
          right = right_velocity_;
          break;
        }
        if (time_ < seg.end()) {
          left = seg.leftVelocityAt(time_);
          right = seg.rightVelocityAt(time_);
          la = seg.left_acceleration;
          ra = seg.right_acceleration;
          until = std::min(until, seg.end());
          break;
        }
      }
      const double d = until - time_;
      left_angle_ += d * (left + 0.5 * la * d);
      right_angle_ += d * (right + 0.5 * ra * d);
      left_velocity_ = left + la * d;
      right_velocity_ = right + ra * d;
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
