#include "yamabico_leg/core/kinematic_simulator.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace yamabico_leg {
namespace core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The quadrature starts from panels that turn by at most this much, so that its five samples
// cannot alias a fast turn; adaptivity then takes care of the rest (transients, lag).
constexpr double kMaxPanelTurn = 0.1;  // rad
constexpr double kMaxPanels = 1e8;
// Position tolerance of the quadrature per second of motion (the Richardson-corrected result is
// usually far better than this).
constexpr double kToleranceRate = 1e-12;  // m/s
constexpr int kMaxDepth = 30;

std::string number(double value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

// "" when `value` is finite and >= (or >) `bound`.
std::string checkBound(const char* name, double value, double bound, bool inclusive) {
  const bool in_range = inclusive ? value >= bound : value > bound;  // false for NaN
  if (!in_range) {
    return std::string(name) + (inclusive ? " must be >= " : " must be > ") + number(bound) +
           ", got " + number(value);
  }
  if (!std::isfinite(value)) return std::string(name) + " must be finite, got " + number(value);
  return "";
}

// The set-point of both wheels from an instant t on: left + left_acceleration * s for s in
// [0, until - t), the same for the right wheel.
struct SetpointPiece {
  double left = 0.0;
  double left_acceleration = 0.0;
  double right = 0.0;
  double right_acceleration = 0.0;
  double until = kInfinity;
};

// `command.profile` sorted by start, without zero-length segments. `until` is always > t.
SetpointPiece setpointFrom(const WheelCommand& command, double before_left, double before_right,
                           double t) {
  SetpointPiece piece;
  const std::vector<WheelSegment>& profile = command.profile;
  if (profile.empty()) {
    piece.left = command.left_velocity;
    piece.right = command.right_velocity;
    return piece;
  }
  if (t < profile.front().start) {
    piece.left = before_left;
    piece.right = before_right;
    piece.until = profile.front().start;
    return piece;
  }
  // The last segment that starts at or before t.
  const auto next = std::upper_bound(
      profile.begin(), profile.end(), t,
      [](double time, const WheelSegment& segment) { return time < segment.start; });
  const WheelSegment& segment = *(next - 1);
  const double next_start = next == profile.end() ? kInfinity : next->start;
  if (t < segment.end()) {
    piece.left = segment.leftVelocityAt(t);
    piece.right = segment.rightVelocityAt(t);
    piece.left_acceleration = segment.left_acceleration;
    piece.right_acceleration = segment.right_acceleration;
    piece.until = std::min(segment.end(), next_start);
  } else if (next == profile.end()) {
    piece.left = command.left_velocity;
    piece.right = command.right_velocity;
  } else {
    // A gap between segments: hold the velocity the previous one ended with.
    piece.left = segment.leftVelocityAt(segment.end());
    piece.right = segment.rightVelocityAt(segment.end());
    piece.until = next_start;
  }
  return piece;
}

// One wheel on one piece, s seconds from its start: set-point c + a s, joint velocity w0 at s = 0.
// With a lag tau the velocity is w(s) = c + a (s - tau) + (w0 - c + a tau) e^(-s/tau).
struct WheelMotion {
  WheelMotion(double setpoint, double acceleration, double w0, double time_constant)
      : c(setpoint),
        a(acceleration),
        tau(time_constant),
        lag(time_constant > 0.0 ? w0 - setpoint + acceleration * time_constant : 0.0) {}

  double velocity(double s) const {
    if (tau <= 0.0) return c + a * s;
    return c + a * (s - tau) + lag * std::exp(-s / tau);
  }
  // The integral of velocity() from 0 to s.
  double angle(double s) const {
    if (tau <= 0.0) return s * (c + 0.5 * a * s);
    return s * (c - a * tau + 0.5 * a * s) - lag * tau * std::expm1(-s / tau);
  }

  double c, a, tau, lag;
};

struct XY {
  double x = 0.0;
  double y = 0.0;
};
XY operator+(const XY& p, const XY& q) { return {p.x + q.x, p.y + q.y}; }
XY operator-(const XY& p, const XY& q) { return {p.x - q.x, p.y - q.y}; }
XY operator*(const XY& p, double k) { return {p.x * k, p.y * k}; }

// Adaptive Simpson on [a, b] given the samples at a, the middle and b, and the whole-interval
// Simpson estimate; returns the Richardson-corrected integral.
template <typename F>
XY adaptiveSimpson(const F& f, double a, double b, const XY& fa, const XY& fm, const XY& fb,
                   const XY& whole, double tolerance, int depth) {
  const double m = 0.5 * (a + b);
  const XY flm = f(0.5 * (a + m));
  const XY frm = f(0.5 * (m + b));
  const XY left = (fa + flm * 4.0 + fm) * ((m - a) / 6.0);
  const XY right = (fm + frm * 4.0 + fb) * ((b - m) / 6.0);
  const XY delta = left + right - whole;
  if (depth <= 0 || std::max(std::abs(delta.x), std::abs(delta.y)) <= 15.0 * tolerance) {
    return left + right + delta * (1.0 / 15.0);
  }
  return adaptiveSimpson(f, a, m, fa, flm, fm, left, 0.5 * tolerance, depth - 1) +
         adaptiveSimpson(f, m, b, fm, frm, fb, right, 0.5 * tolerance, depth - 1);
}

// The motion of the centre over `duration` seconds of the two wheel motions, from heading
// `theta0`; `left_ground` and `right_ground` are the ground travel per joint radian (true radius
// times slip). theta and s are exact; x and y are the quadrature of v (cos, sin) theta.
PathState poseIncrement(const WheelMotion& left, const WheelMotion& right, double left_ground,
                        double right_ground, double tread, double duration, double theta0) {
  const auto turned = [&](double s) {
    return (right_ground * right.angle(s) - left_ground * left.angle(s)) / tread;
  };
  const auto yaw_rate = [&](double s) {
    return (right_ground * right.velocity(s) - left_ground * left.velocity(s)) / tread;
  };
  const auto integrand = [&](double s) {
    const double v = 0.5 * (right_ground * right.velocity(s) + left_ground * left.velocity(s));
    const double theta = theta0 + turned(s);
    return XY{v * std::cos(theta), v * std::sin(theta)};
  };

  const double turn =
      duration * std::max({std::abs(yaw_rate(0.0)), std::abs(yaw_rate(0.5 * duration)),
                           std::abs(yaw_rate(duration))});
  const int panels =
      static_cast<int>(std::min(kMaxPanels, std::max(1.0, std::ceil(turn / kMaxPanelTurn))));
  XY sum;
  double a = 0.0;
  XY fa = integrand(a);
  for (int i = 1; i <= panels; ++i) {
    const double b = i == panels ? duration : duration * i / panels;
    const XY fm = integrand(0.5 * (a + b));
    const XY fb = integrand(b);
    const XY whole = (fa + fm * 4.0 + fb) * ((b - a) / 6.0);
    sum = sum +
          adaptiveSimpson(integrand, a, b, fa, fm, fb, whole, kToleranceRate * (b - a), kMaxDepth);
    a = b;
    fa = fb;
  }
  PathState increment;
  increment.x = sum.x;
  increment.y = sum.y;
  increment.theta = turned(duration);
  increment.s = 0.5 * (right_ground * right.angle(duration) + left_ground * left.angle(duration));
  return increment;
}

// Kahan summation: over a long run the many small increments would otherwise drift by rounding
// (about 2e-10 rad after 600 s at 100 Hz).
void addCompensated(double value, double* sum, double* compensation) {
  const double corrected = value - *compensation;
  const double total = *sum + corrected;
  *compensation = (total - *sum) - corrected;
  *sum = total;
}

double encoderAngle(double angle, int ticks_per_rev) {
  if (ticks_per_rev <= 0) return angle;
  const double tick = 2.0 * kPi / ticks_per_rev;
  return std::floor(angle / tick) * tick;
}

bool allFinite(std::initializer_list<double> values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

}  // namespace

std::string SimulatorOptions::validate() const {
  std::string problem = checkBound("motor_time_constant", motor_time_constant, 0.0, true);
  if (problem.empty() && encoder_ticks_per_rev < 0) {
    problem = "encoder_ticks_per_rev must be >= 0, got " + std::to_string(encoder_ticks_per_rev);
  }
  // The true radius wheel_radius * (1 + error) must stay positive.
  if (problem.empty()) problem = checkBound("left_radius_error", left_radius_error, -1.0, false);
  if (problem.empty()) problem = checkBound("right_radius_error", right_radius_error, -1.0, false);
  if (problem.empty()) problem = checkBound("slip_noise", slip_noise, 0.0, true);
  return problem;
}

KinematicSimulator::KinematicSimulator(double tread, double wheel_radius,
                                       const SimulatorOptions& options)
    : tread_(tread), wheel_radius_(wheel_radius), options_(options), rng_(options.seed) {
  std::string problem = checkBound("tread", tread, 0.0, false);
  if (problem.empty()) problem = checkBound("wheel_radius", wheel_radius, 0.0, false);
  if (problem.empty()) problem = options.validate();
  if (!problem.empty()) throw std::invalid_argument(problem);
}

bool KinematicSimulator::read(double time, WheelReading* reading, std::string* error) {
  if (!std::isfinite(time)) {
    if (error) *error = "read time must be finite, got " + number(time);
    return false;
  }
  advanceTo(time);
  if (!read_fault_.empty()) {
    if (error) *error = read_fault_;
    read_fault_.clear();
    return false;
  }
  if (reading) {
    reading->time = time_;
    reading->left_angle = encoderAngle(left_angle_, options_.encoder_ticks_per_rev);
    reading->right_angle = encoderAngle(right_angle_, options_.encoder_ticks_per_rev);
    reading->left_velocity = left_velocity_;
    reading->right_velocity = right_velocity_;
  }
  return true;
}

bool KinematicSimulator::write(const WheelCommand& command, std::string* error) {
  const auto fail = [error](const std::string& message) {
    if (error) *error = message;
    return false;
  };
  if (!allFinite({command.left_velocity, command.right_velocity})) {
    return fail("wheel command velocities must be finite, got left " +
                number(command.left_velocity) + ", right " + number(command.right_velocity));
  }
  for (size_t i = 0; i < command.profile.size(); ++i) {
    const WheelSegment& segment = command.profile[i];
    if (!allFinite({segment.start, segment.duration, segment.left_velocity, segment.right_velocity,
                    segment.left_acceleration, segment.right_acceleration})) {
      return fail("wheel command profile segment " + std::to_string(i) + " has a non-finite value");
    }
    if (segment.duration < 0.0) {
      return fail("wheel command profile segment " + std::to_string(i) +
                  " has a negative duration, got " + number(segment.duration));
    }
  }
  const SetpointPiece now = setpointFrom(command_, before_left_, before_right_, time_);
  before_left_ = now.left;
  before_right_ = now.right;
  // Stored in place (the vector keeps its capacity: no allocation per write).
  command_.left_velocity = command.left_velocity;
  command_.right_velocity = command.right_velocity;
  command_.profile.clear();
  for (const WheelSegment& segment : command.profile) {
    if (segment.duration > 0.0) command_.profile.push_back(segment);
  }
  const auto by_start = [](const WheelSegment& p, const WheelSegment& q) {
    return p.start < q.start;
  };
  if (!std::is_sorted(command_.profile.begin(), command_.profile.end(), by_start)) {
    std::stable_sort(command_.profile.begin(), command_.profile.end(), by_start);
  }
  return true;
}

void KinematicSimulator::advanceTo(double time) {
  if (!(time > time_)) return;
  double left_slip = 1.0;
  double right_slip = 1.0;
  if (options_.slip_noise > 0.0) {
    left_slip += options_.slip_noise * slip_distribution_(rng_);
    right_slip += options_.slip_noise * slip_distribution_(rng_);
  }
  const double left_ground = wheel_radius_ * (1.0 + options_.left_radius_error) * left_slip;
  const double right_ground = wheel_radius_ * (1.0 + options_.right_radius_error) * right_slip;
  const double tau = options_.motor_time_constant;

  // Piece by piece, on each of which both set-points are linear in time.
  double t = time_;
  while (t < time) {
    const SetpointPiece piece = setpointFrom(command_, before_left_, before_right_, t);
    const double end = std::min(piece.until, time);
    const double duration = end - t;
    const WheelMotion left(piece.left, piece.left_acceleration, left_velocity_, tau);
    const WheelMotion right(piece.right, piece.right_acceleration, right_velocity_, tau);
    const PathState increment =
        poseIncrement(left, right, left_ground, right_ground, tread_, duration, true_pose_.theta);
    addCompensated(increment.x, &true_pose_.x, &pose_compensation_.x);
    addCompensated(increment.y, &true_pose_.y, &pose_compensation_.y);
    addCompensated(increment.theta, &true_pose_.theta, &pose_compensation_.theta);
    addCompensated(increment.s, &true_pose_.s, &pose_compensation_.s);
    addCompensated(left.angle(duration), &left_angle_, &left_angle_compensation_);
    addCompensated(right.angle(duration), &right_angle_, &right_angle_compensation_);
    left_velocity_ = left.velocity(duration);
    right_velocity_ = right.velocity(duration);
    t = end;
  }
  time_ = time;
}

}  // namespace core
}  // namespace yamabico_leg
