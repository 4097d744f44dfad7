// SS and DD of a long life as a base plus a small offset (doc/architecture.md "Coordinates at a
// long life"). The engine's path state holds s and theta as offsets from the base, so that what
// it plans and locates (SSO and DDO, `and stop` landings, interval thresholds) keeps the spacing
// of small doubles at a year, where SS = 1.6e7 m and DD = 1e7 rad are spaced 1.9e-9 apart:
//   SS = ss_base + s, ss_base a whole number of metres (exact in a double);
//   DD = 2 pi turns + theta, whole turns: cos and sin of theta are those of DD, so the path
//   integration uses theta as it is.
// The status, the replies and absolute targets (`until SS = k`, `update (DD, v)`) are absolute.
#pragma once

#include <cmath>

namespace yamabico_leg {
namespace core {
namespace engine {

class CoordinateBase {
 public:
  // The offsets are moved into the base once beyond this: spaced 1.4e-14 there.
  static constexpr double kRebaseAt = 64.0;  // m or rad
  // 2 pi as two doubles: hi + lo to 1e-32.
  static constexpr double kTwoPiHi = 6.283185307179586;
  static constexpr double kTwoPiLo = 2.4492935982947064e-16;

  // The absolute SS of offset `s`, DD of offset `theta`.
  double ss(double s) const { return ss_base_ + s; }
  double dd(double theta) const;
  // The offsets of absolute values (a target k, to compare with the path state).
  double ssOffset(double ss) const { return ss - ss_base_; }
  double ddOffset(double dd) const;

  // `update (SS, v)` / `update (DD, v)`: the base taken from v; returns v's offset (exact for SS).
  double setSs(double ss);
  double setDd(double dd);
  // Moves the whole metres of `s` (whole turns of `theta`) into the base when |s| (|theta|) is at
  // least kRebaseAt: returns the shift every offset along it must take (0: none).
  double rebaseSs(double s);
  double rebaseDd(double theta);

  double ssBase() const { return ss_base_; }
  double turns() const { return turns_; }

 private:
  // 2 pi turns_ as hi + lo (hi the rounded product, lo its error and turns_ * kTwoPiLo).
  void turnsTimesTwoPi(double* hi, double* lo) const;

  double ss_base_ = 0.0;  // m, a whole number
  double turns_ = 0.0;    // a whole number
};

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
