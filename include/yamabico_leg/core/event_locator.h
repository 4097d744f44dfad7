// Locating events inside a control period (doc/architecture.md "Events inside a control period"):
// the first instant in a piece at which a quantity reaches its target from the armed side.
#pragma once

#include <functional>
#include <optional>

namespace yamabico_leg {
namespace core {

// a t^2 + b t + c.
struct Quadratic {
  double a = 0.0;
  double b = 0.0;
  double c = 0.0;
  double at(double t) const { return c + t * (b + t * a); }
};

// Tolerance with which a reached target counts as reached (rounding of values of order 1..100).
constexpr double kReachTolerance = 1e-12;

// First t in [0, h] with side * (q(t) - k) >= 0 (side +1: reaching k from below, -1: from
// above), in closed form. Nothing when q does not get there within the piece.
std::optional<double> firstReach(const Quadratic& q, double k, int side, double h);

// First t in [0, h] with g(t) >= 0 for a continuous g, by sampling the piece at `samples`
// points and refining the first sign change to rounding (Illinois regula falsi).
std::optional<double> firstNonNegative(const std::function<double(double)>& g, double h,
                                       int samples = 8);

}  // namespace core
}  // namespace yamabico_leg
