#include "yamabico_leg/core/event_locator.h"

#include <cmath>
#include <limits>
#include <vector>

namespace yamabico_leg {
namespace core {

std::optional<double> firstReach(const Quadratic& q, double k, int side, double h) {
  // g(t) = side * (q(t) - k); g(0) < 0 unless already reached.
  const double a = side * q.a;
  const double b = side * q.b;
  const double c = side * (q.c - k);
  if (c >= -kReachTolerance) return 0.0;
  const double slack = h * 1e-12;
  double root;
  if (std::abs(a) * h <= 1e-15 * std::abs(b)) {  // linear
    if (b <= 0.0) return std::nullopt;
    root = -c / b;
  } else {
    const double disc = b * b - 4.0 * a * c;
    if (disc < 0.0) return std::nullopt;
    // Numerically stable roots; c < 0 so they are r1 = qq / a and r2 = c / qq.
    const double qq = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    const double r1 = qq / a;
    const double r2 = qq != 0.0 ? c / qq : r1;
    root = std::numeric_limits<double>::infinity();
    for (double r : {r1, r2}) {
      if (r > 0.0 && r < root) root = r;
    }
    if (!std::isfinite(root)) return std::nullopt;
  }
  if (root > h + slack) return std::nullopt;
  return std::min(root, h);
}

std::optional<double> firstNonNegative(const std::function<double(double)>& g, double h,
                                       int samples) {
  double lo = 0.0;
  double glo = g(0.0);
  if (glo >= -kReachTolerance) return 0.0;
  if (h <= 0.0) return std::nullopt;
  for (int i = 1; i <= samples; ++i) {
    const double hi = (i == samples) ? h : h * i / samples;
    const double ghi = g(hi);
    if (ghi >= 0.0) {
      // Illinois regula falsi on [lo, hi] with g(lo) < 0 <= g(hi).
      double a = lo, fa = glo, b = hi, fb = ghi;
      int side = 0;
      for (int it = 0; it < 100 && (b - a) > 1e-15 * (1.0 + h); ++it) {
        double c = (a * fb - b * fa) / (fb - fa);
        if (!(c > a && c < b)) c = 0.5 * (a + b);
        const double fc = g(c);
        if (fc >= 0.0) {
          b = c;
          fb = fc;
          if (side == +1) fa *= 0.5;
          side = +1;
        } else {
          a = c;
          fa = fc;
          if (side == -1) fb *= 0.5;
          side = -1;
        }
        if (fc == 0.0) break;
      }
      return b;
    }
    lo = hi;
    glo = ghi;
  }
  return std::nullopt;
}

}  // namespace core
}  // namespace yamabico_leg
