#include "yamabico_leg/core/engine/coordinate_base.h"

namespace yamabico_leg {
namespace core {
namespace engine {
namespace {

// An offset to move into the base: past the threshold and finite (a broken reading, which the
// engine refuses elsewhere, leaves the base finite).
bool rebased(double offset) {
  return std::abs(offset) >= CoordinateBase::kRebaseAt && std::isfinite(offset);
}

}  // namespace

void CoordinateBase::turnsTimesTwoPi(double* hi, double* lo) const {
  *hi = turns_ * kTwoPiHi;
  *lo = std::fma(turns_, kTwoPiHi, -*hi) + turns_ * kTwoPiLo;
}

double CoordinateBase::dd(double theta) const {
  if (turns_ == 0.0) return theta;
  double hi, lo;
  turnsTimesTwoPi(&hi, &lo);
  return hi + (lo + theta);
}

double CoordinateBase::ddOffset(double dd) const {
  if (turns_ == 0.0) return dd;
  double hi, lo;
  turnsTimesTwoPi(&hi, &lo);
  return (dd - hi) - lo;  // dd - hi is exact near hi (Sterbenz)
}

double CoordinateBase::setSs(double ss) {
  ss_base_ = std::nearbyint(ss);
  return ss - ss_base_;  // exact: |ss - base| <= 0.5 and ss's spacing is at most the base's
}

double CoordinateBase::setDd(double dd) {
  turns_ = std::nearbyint(dd / kTwoPiHi);
  return ddOffset(dd);
}

double CoordinateBase::rebaseSs(double s) {
  if (!rebased(s)) return 0.0;
  const double metres = std::nearbyint(s);
  ss_base_ += metres;  // whole numbers below 2^53: exact
  return -metres;
}

double CoordinateBase::rebaseDd(double theta) {
  if (!rebased(theta)) return 0.0;
  const double turns = std::nearbyint(theta / kTwoPiHi);
  turns_ += turns;
  return -(turns * kTwoPiHi + turns * kTwoPiLo);
}

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
