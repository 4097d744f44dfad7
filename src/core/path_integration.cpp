#include "yamabico_leg/core/path_integration.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace yamabico_leg {
namespace core {
namespace {

// 6-point Gauss-Legendre nodes and weights on [-1, 1]. On a sub-piece that turns by at most
// kMaxTurnPerSubpiece the relative error for v cos(theta) is below 1e-16 (the error term scales
// as the turn to the 12th power over 12!).
constexpr int kNodes = 6;
constexpr double kGaussNodes[kNodes] = {-0.932469514203152,  -0.6612093864662645,
                                        -0.2386191860831969, 0.2386191860831969,
                                        0.6612093864662645,  0.932469514203152};
constexpr double kGaussWeights[kNodes] = {0.1713244923791704, 0.3607615730481386,
                                          0.4679139345726910, 0.4679139345726910,
                                          0.3607615730481386, 0.1713244923791704};
constexpr double kMaxTurnPerSubpiece = 0.5;  // rad
constexpr double kMaxSubpieces = 1e8;        // far below INT_MAX

// Largest |p(t)| for t in [0, h] for a quadratic p.
double maxAbs(const SpeedPolynomial& p, double h) {
  double m = std::max(std::abs(p.at(0.0)), std::abs(p.at(h)));
  if (p.c2 != 0.0) {
    const double vertex = -p.c1 / (2.0 * p.c2);
    if (vertex > 0.0 && vertex < h) m = std::max(m, std::abs(p.at(vertex)));
  }
  return m;
}

}  // namespace

PathState advancePath(const PathState& start, const WheelSpeedPiece& piece, double tread,
                      double duration) {
  const SpeedPolynomial& l = piece.left;
  const SpeedPolynomial& r = piece.right;
  const SpeedPolynomial v{0.5 * (r.c0 + l.c0), 0.5 * (r.c1 + l.c1), 0.5 * (r.c2 + l.c2)};
  const SpeedPolynomial w{(r.c0 - l.c0) / tread, (r.c1 - l.c1) / tread, (r.c2 - l.c2) / tread};

  PathState end;
  end.s = start.s + v.integral(duration);
  end.theta = start.theta + w.integral(duration);
  if (duration <= 0.0) {
    end.x = start.x;
    end.y = start.y;
    return end;
  }
  // Constant speeds (to rounding): the exact circular arc (or straight line) in closed form.
  {
    const double T = duration;
    const double dtheta = 0.125 * std::abs(w.c1) * T * T + 0.13 * std::abs(w.c2) * T * T * T;
    const double dv = 0.5 * std::abs(v.c1) * T + std::abs(v.c2) * T * T;
    const double ds = end.s - start.s;
    const double turned = end.theta - start.theta;
    const double bound = (std::abs(ds) + dv * T) * dtheta + dv * T * std::abs(turned);
    if (bound <= 1e-15) {
      const double half = 0.5 * turned;
      const double sinc = std::abs(half) < 1e-4 ? 1.0 - half * half / 6.0 : std::sin(half) / half;
      const double heading = start.theta + half;
      end.x = start.x + ds * sinc * std::cos(heading);
      end.y = start.y + ds * sinc * std::sin(heading);
      return end;
    }
  }
  const double turn = maxAbs(w, duration) * duration;
  // A non-finite or astronomically large turn (wheel speeds near the double range) has no
  // meaningful path and would overflow the int conversion: refuse it. The command ranges
  // (doc/semantics.md, value ranges) keep every accepted command far below this.
  if (!std::isfinite(turn) || !std::isfinite(end.s) || turn > kMaxTurnPerSubpiece * kMaxSubpieces) {
    throw std::invalid_argument("advancePath: the piece turns by " + std::to_string(turn) +
                                " rad in " + std::to_string(duration) +
                                " s (non-finite or beyond " + std::to_string(kMaxSubpieces) +
                                " sub-pieces)");
  }
  const int subpieces = std::max(1, static_cast<int>(std::ceil(turn / kMaxTurnPerSubpiece)));
  const double width = duration / subpieces;
  double dx = 0.0;
  double dy = 0.0;
  for (int i = 0; i < subpieces; ++i) {
    const double mid = (i + 0.5) * width;
    double sx = 0.0;
    double sy = 0.0;
    for (int n = 0; n < kNodes; ++n) {
      const double t = mid + 0.5 * width * kGaussNodes[n];
      const double speed = v.at(t);
      const double theta = start.theta + w.integral(t);
      sx += kGaussWeights[n] * speed * std::cos(theta);
      sy += kGaussWeights[n] * speed * std::sin(theta);
    }
    dx += 0.5 * width * sx;
    dy += 0.5 * width * sy;
  }
  end.x = start.x + dx;
  end.y = start.y + dy;
  return end;
}

}  // namespace core
}  // namespace yamabico_leg
