#include "yamabico_leg/core/transient_profiler.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace yamabico_leg {
namespace core {

TransientProfiler::TransientProfiler(double acceleration, TransientMode mode)
    : acceleration_(acceleration), mode_(mode) {}

void TransientProfiler::reset(double right, double left) {
  right_ = Wheel{right, right, 0.0, 0.0};
  left_ = Wheel{left, left, 0.0, 0.0};
}

void TransientProfiler::setTargets(double right, double left, double acceleration) {
  setTargets(right, left, acceleration, mode_);
}

void TransientProfiler::setTargets(double right, double left, double acceleration,
                                   TransientMode mode) {
  const double a = acceleration > 0.0 ? acceleration : acceleration_;
  right_.target = right;
  left_.target = left;
  const double dr = right - right_.speed;
  const double dl = left - left_.speed;
  if (mode == TransientMode::kSynchronized) {
    // Both wheels arrive together (doc/contract.md 4.3): the larger change sets the duration.
    const double duration = std::max(std::abs(dr), std::abs(dl)) / a;
    for (Wheel* wheel : {&right_, &left_}) {
      const double change = wheel->target - wheel->speed;
      wheel->remaining = change == 0.0 ? 0.0 : duration;
      wheel->acceleration = change == 0.0 ? 0.0 : change / duration;
    }
  } else {
    for (Wheel* wheel : {&right_, &left_}) {
      const double change = wheel->target - wheel->speed;
      wheel->remaining = std::abs(change) / a;
      wheel->acceleration = change == 0.0 ? 0.0 : std::copysign(a, change);
    }
  }
}

double TransientProfiler::timeToBreakpoint() const {
  double t = std::numeric_limits<double>::infinity();
  if (right_.remaining > 0.0) t = std::min(t, right_.remaining);
  if (left_.remaining > 0.0) t = std::min(t, left_.remaining);
  return t;
}

WheelSpeedPiece TransientProfiler::piece() const {
  WheelSpeedPiece p;
  p.right = SpeedPolynomial{right_.speed, right_.acceleration, 0.0};
  p.left = SpeedPolynomial{left_.speed, left_.acceleration, 0.0};
  return p;
}

void TransientProfiler::advanceWheel(Wheel* wheel, double dt) {
  if (wheel->remaining <= 0.0) return;
  // Arrival is snapped to the exact target so that CNS, STR and `speed =` hold exactly there.
  if (dt >= wheel->remaining - 1e-12) {
    wheel->speed = wheel->target;
    wheel->acceleration = 0.0;
    wheel->remaining = 0.0;
  } else {
    wheel->speed += wheel->acceleration * dt;
    wheel->remaining -= dt;
  }
}

void TransientProfiler::advance(double dt) {
  advanceWheel(&right_, dt);
  advanceWheel(&left_, dt);
}

}  // namespace core
}  // namespace yamabico_leg
