#include "yamabico_leg/core/engine/condition_model.h"

#include <algorithm>
#include <cmath>

namespace yamabico_leg {
namespace core {
namespace engine {
namespace {

bool isAngular(Variable v) { return v == Variable::kDD || v == Variable::kDDO; }

}  // namespace

ConditionModel::ConditionModel(const WheelSpeedPiece& piece, const PathState& start,
                               bool constant_speed, const LegParameters& parameters,
                               const CoordinateBase& base)
    : piece_(piece),
      start_(start),
      base_(base),
      constant_speed_(constant_speed),
      tread_(parameters.geometry().tread),
      acceleration_(parameters.acceleration),
      transient_(parameters.transient) {}

Quadratic ConditionModel::arcLength() const {
  return {0.25 * (piece_.right.c1 + piece_.left.c1), 0.5 * (piece_.right.c0 + piece_.left.c0),
          start_.s};
}

Quadratic ConditionModel::heading() const {
  return {0.5 * (piece_.right.c1 - piece_.left.c1) / tread_,
          (piece_.right.c0 - piece_.left.c0) / tread_, start_.theta};
}

std::optional<Quadratic> ConditionModel::quadratic(const TerminatingCondition& c,
                                                   const Latch& latch, bool spin) const {
  const double vr0 = piece_.right.c0, ar = piece_.right.c1;
  const double vl0 = piece_.left.c0, al = piece_.left.c1;
  if (c.kind == TerminatingCondition::Kind::kSpeed) {
    if (spin) return Quadratic{0.0, ar, vr0};
    return Quadratic{0.0, 0.5 * (ar + al), 0.5 * (vr0 + vl0)};
  }
  switch (c.variable) {
    case Variable::kSS:
      return arcLength();
    case Variable::kSSO: {
      const Quadratic ss = arcLength();
      return Quadratic{ss.a, ss.b, ss.c - latch.s0};
    }
    case Variable::kDD:
      return heading();
    case Variable::kDDO: {
      const Quadratic dd = heading();
      return Quadratic{dd.a, dd.b, dd.c - latch.d0};
    }
    case Variable::kVR:
      return Quadratic{0.0, ar, vr0};
    case Variable::kVL:
      return Quadratic{0.0, al, vl0};
    default:
      return std::nullopt;
  }
}

double ConditionModel::value(const TerminatingCondition& c, const Latch& latch, bool spin) const {
  if (const std::optional<Quadratic> q = quadratic(c, latch, spin)) return q->c;
  switch (c.variable) {
    case Variable::kXX:
      return start_.x;
    case Variable::kYY:
      return start_.y;
    case Variable::kXXO:
      return start_.x - latch.x0;
    case Variable::kYYO:
      return start_.y - latch.y0;
    default:
      return 0.0;  // not reached: every other variable is a quadratic
  }
}

double ConditionModel::target(const TerminatingCondition& c) const {
  if (c.kind != TerminatingCondition::Kind::kVariable) return c.value;
  if (c.variable == Variable::kSS) return base_.ssOffset(c.value);
  if (c.variable == Variable::kDD) return base_.ddOffset(c.value);
  return c.value;
}

std::optional<double> ConditionModel::locate(const ArmedCondition& armed, const Latch& latch,
                                             bool spin, double h) const {
  const TerminatingCondition& c = armed.condition;
  switch (c.kind) {
    case TerminatingCondition::Kind::kConstantSpeed:
      if (constant_speed_) return 0.0;
      return std::nullopt;  // becomes true only at a breakpoint, i.e. at the start of a piece
    case TerminatingCondition::Kind::kStraight: {
      // |d(t)| <= tolerance with d = VR - VL linear on the piece.
      const double d0 = piece_.right.c0 - piece_.left.c0;
      const double d1 = piece_.right.c1 - piece_.left.c1;
      if (std::abs(d0) <= kStraightTolerance) return 0.0;
      if (d0 * d1 >= 0.0) return std::nullopt;
      // Aim at half the band: the first instant of |d| <= tolerance is at most
      // 0.5e-9 / |d'| earlier, and rounding cannot leave the located instant outside the band.
      const double t = (std::abs(d0) - 0.5 * kStraightTolerance) / std::abs(d1);
      if (t <= h) return t;
      return std::nullopt;
    }
    default:
      break;
  }
  if (const std::optional<Quadratic> q = quadratic(c, latch, spin)) {
    return firstReach(*q, target(c), armed.side, h);
  }
  // XX YY XXO YYO: a bracketed root of the integrated position.
  const bool is_x = c.variable == Variable::kXX || c.variable == Variable::kXXO;
  const double offset = c.variable == Variable::kXXO   ? latch.x0
                        : c.variable == Variable::kYYO ? latch.y0
                                                       : 0.0;
  const double now = (is_x ? start_.x : start_.y) - offset;
  // Cheap reject: the position cannot move more than the top speed times h.
  const double vmax = 0.5 * (std::max(std::abs(piece_.right.c0), std::abs(piece_.right.at(h))) +
                             std::max(std::abs(piece_.left.c0), std::abs(piece_.left.at(h))));
  if (armed.side * (now - c.value) + vmax * h < -kReachTolerance) return std::nullopt;
  auto g = [&](double t) {
    const PathState p = advancePath(start_, piece_, tread_, t);
    return armed.side * (((is_x ? p.x : p.y) - offset) - c.value);
  };
  return firstNonNegative(g, h, 8);
}

double ConditionModel::brakingDisplacement(double vr, double vl, bool angular) const {
  double dr, dl;
  if (transient_ == TransientMode::kSynchronized) {
    const double t = std::max(std::abs(vr), std::abs(vl)) / acceleration_;
    dr = 0.5 * vr * t;
    dl = 0.5 * vl * t;
  } else {
    dr = 0.5 * vr * std::abs(vr) / acceleration_;
    dl = 0.5 * vl * std::abs(vl) / acceleration_;
  }
  return angular ? (dr - dl) / tread_ : 0.5 * (dr + dl);
}

// f(t) = braking displacement - remaining way along the armed side; the brake instant is where
// it reaches 0 (doc/semantics.md, "`and stop`").
std::optional<double> ConditionModel::locateBrake(const ArmedCondition& armed, const Latch& latch,
                                                  double h) const {
  const Quadratic q = quadratic(armed.condition, latch, false).value_or(Quadratic{});
  const bool angular = isAngular(armed.condition.variable);
  auto g = [&](double t) {
    const double remaining = armed.side * (target(armed.condition) - q.at(t));
    const double braking =
        armed.side * brakingDisplacement(piece_.right.at(t), piece_.left.at(t), angular);
    return braking - remaining;  // >= 0: time to brake
  };
  return firstNonNegative(g, h, 4);
}

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
