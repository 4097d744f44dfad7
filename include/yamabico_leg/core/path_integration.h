// Integration of the robot's centre along a piece on which each wheel's surface speed is a
// polynomial of degree <= 2 in time. On a transient piece (uniform wheel accelerations, paper
// 2.2.1 (4)) the path is a trochoid: DD and SS are polynomials, XX and YY are Fresnel-like
// integrals, evaluated here by Gauss-Legendre quadrature on sub-pieces of small turning angle,
// which is exact to rounding for these smooth integrands.
#pragma once

namespace yamabico_leg {
namespace core {

// Position and travelled distance of the robot's centre: XX YY DD SS of the leg status.
struct PathState {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;  // continuous (unwrapped)
  double s = 0.0;      // signed arc length
};

// c0 + c1 t + c2 t^2, t in seconds from the start of the piece.
struct SpeedPolynomial {
  double c0 = 0.0;
  double c1 = 0.0;
  double c2 = 0.0;

  double at(double t) const { return c0 + t * (c1 + t * c2); }
  // Integral from 0 to t.
  double integral(double t) const { return t * (c0 + t * (c1 / 2.0 + t * c2 / 3.0)); }
};

// Wheel surface speeds (m/s) on a piece; the centre speed is their mean and the yaw rate their
// difference over the tread (paper 2.2.1).
struct WheelSpeedPiece {
  SpeedPolynomial left;
  SpeedPolynomial right;
};

// The state `duration` seconds after `start` along `piece`.
PathState advancePath(const PathState& start, const WheelSpeedPiece& piece, double tread,
                      double duration);

}  // namespace core
}  // namespace yamabico_leg
