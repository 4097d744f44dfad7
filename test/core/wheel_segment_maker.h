// A WheelSegment from its six numbers, in the order the tests write them (shared by the core
// tests that build wheel profiles by hand).
#pragma once

#include "yamabico_leg/core/wheel_interface.h"

namespace yamabico_leg {
namespace core {
namespace testing_support {

inline WheelSegment segment(double start, double duration, double left, double right,
                            double left_acceleration, double right_acceleration) {
  WheelSegment s;
  s.start = start;
  s.duration = duration;
  s.left_velocity = left;
  s.right_velocity = right;
  s.left_acceleration = left_acceleration;
  s.right_acceleration = right_acceleration;
  return s;
}

}  // namespace testing_support
}  // namespace core
}  // namespace yamabico_leg
