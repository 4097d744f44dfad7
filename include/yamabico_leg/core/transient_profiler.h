// The transient speed profiler (paper 2.2.1 (4), doc/contract.md 4.3): when a command starts, each
// wheel moves from its present speed to its new target speed with uniform acceleration.
#pragma once

#include "yamabico_leg/core/leg_parameters.h"
#include "yamabico_leg/core/path_integration.h"

namespace yamabico_leg {
namespace core {

class TransientProfiler {
 public:
  TransientProfiler(double acceleration, TransientMode mode);

  // Starts a transient to the given wheel surface speeds (m/s). `acceleration` <= 0 means the
  // profiler's own. Synchronized: the wheel with the larger change uses the acceleration and the
  // other one is scaled to arrive at the same instant; independent: each uses it.
  void setTargets(double right, double left, double acceleration = 0.0);
  // As above in the given mode, whatever the profiler's own (a stop is always synchronized:
  // doc/contract.md 7.2, the path keeps its curvature while braking).
  void setTargets(double right, double left, double acceleration, TransientMode mode);
  // Jumps to the given speeds with no transient (emergency stop, initial state).
  void reset(double right, double left);

  double right() const { return right_.speed; }
  double left() const { return left_.speed; }
  double rightTarget() const { return right_.target; }
  double leftTarget() const { return left_.target; }
  double rightAcceleration() const { return right_.acceleration; }
  double leftAcceleration() const { return left_.acceleration; }
  // Both wheels at their targets (the leg's CNS).
  bool constantSpeed() const { return right_.remaining <= 0.0 && left_.remaining <= 0.0; }
  // Seconds until the next wheel reaches its target; +inf when both are there.
  double timeToBreakpoint() const;
  // The wheel speeds from now on, valid until the next breakpoint.
  WheelSpeedPiece piece() const;
  // Advances by `dt` <= timeToBreakpoint(); a wheel that arrives is set exactly to its target.
  void advance(double dt);

  double acceleration() const { return acceleration_; }
  TransientMode mode() const { return mode_; }
  // The acceleration and mode of the transients that start from now on (runtime settings,
  // doc/contract.md 7.3). The transient under way keeps its own per-wheel accelerations.
  void setDefaults(double acceleration, TransientMode mode) {
    acceleration_ = acceleration;
    mode_ = mode;
  }

 private:
  struct Wheel {
    double speed = 0.0;
    double target = 0.0;
    double acceleration = 0.0;  // signed, m/s^2
    double remaining = 0.0;     // s until `target`; 0 when there
  };
  static void advanceWheel(Wheel* wheel, double dt);

  double acceleration_;
  TransientMode mode_;
  Wheel right_;
  Wheel left_;
};

}  // namespace core
}  // namespace yamabico_leg
