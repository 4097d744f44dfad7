// The leg's quantities on one piece of a control period (paper 2.2.1 (4): constant wheel
// accelerations between breakpoints), and the instants at which they reach a target: terminating
// conditions, the `and stop` brake instant and interval-signal thresholds (doc/semantics.md,
// terminating conditions; doc/semantics.md, "`and stop`").
#pragma once

#include <optional>

#include "yamabico_leg/core/engine/coordinate_base.h"
#include "yamabico_leg/core/event_locator.h"
#include "yamabico_leg/core/leg_parameters.h"
#include "yamabico_leg/core/motion_command.h"
#include "yamabico_leg/core/path_integration.h"

namespace yamabico_leg {
namespace core {
namespace engine {

// Reference values latched at the start of the most recent command affecting each: the offsets
// XXO YYO DDO SSO are measured from them (doc/semantics.md, offsets).
struct Latch {
  double x0 = 0.0, y0 = 0.0, d0 = 0.0, s0 = 0.0;
};

// A terminating condition armed at its command's start on the side of its value then
// (doc/semantics.md, terminating conditions).
struct ArmedCondition {
  TerminatingCondition condition;
  int side = +1;  // +1: satisfied when the value reaches >= k; -1: <= k; 0: satisfied at once
};

// A value within this of its target when the condition is armed is satisfied at once.
constexpr double kArmTolerance = 1e-9;

// One piece: wheel speeds v(t) = c0 + c1 t for t in [0, h] from the pose `start`, whose s and
// theta are offsets from `base`.
class ConditionModel {
 public:
  ConditionModel(const WheelSpeedPiece& piece, const PathState& start, bool constant_speed,
                 const LegParameters& parameters, const CoordinateBase& base);

  // SS(t) and DD(t): integrals of the centre speed and of the yaw rate (VR - VL) / tread.
  Quadratic arcLength() const;
  Quadratic heading() const;

  // The condition's value as a quadratic in t: SS SSO DD DDO VR VL and `speed` (the centre
  // speed, the right wheel's for spin). Nothing for XX YY XXO YYO (not polynomial), STR, CNS.
  std::optional<Quadratic> quadratic(const TerminatingCondition& condition, const Latch& latch,
                                     bool spin) const;
  // The condition's value at t = 0 (kVariable and kSpeed); SS and DD as offsets from the base.
  double value(const TerminatingCondition& condition, const Latch& latch, bool spin) const;
  // The condition's target k in the terms of value(): an absolute SS or DD as its offset.
  double target(const TerminatingCondition& condition) const;
  // First t in [0, h] at which the armed condition holds.
  std::optional<double> locate(const ArmedCondition& armed, const Latch& latch, bool spin,
                               double h) const;
  // First t in [0, h] at which braking to rest now at `acceleration` would end exactly on the
  // `and stop` condition's target.
  std::optional<double> locateBrake(const ArmedCondition& armed, const Latch& latch,
                                    double h) const;
  // SS-like (or DD-like when `angular`) displacement still to come if both wheels brake to rest
  // now from (vr, vl) at the profiler's acceleration.
  double brakingDisplacement(double vr, double vl, bool angular) const;

  const WheelSpeedPiece& piece() const { return piece_; }
  const PathState& start() const { return start_; }

 private:
  WheelSpeedPiece piece_;
  PathState start_;
  CoordinateBase base_;
  bool constant_speed_;
  double tread_;
  double acceleration_;
  TransientMode transient_;
};

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
