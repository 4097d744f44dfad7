// Unit tests of the odometry (doc/semantics.md "Odometry": from the encoders alone; exact for the
// ideal base, transients included). Expected values come from closed forms written here and from a
// composite Simpson integration of the known wheel-speed profile written here, never from the code
// under test.
#include "yamabico_leg/core/odometry.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "wheel_segment_maker.h"
#include "yamabico_leg/core/kinematic_simulator.h"
#include "yamabico_leg/core/leg_engine.h"

namespace yamabico_leg {
namespace core {
namespace {

using testing_support::segment;

constexpr double kTread = 0.36;  // m (LegParameters default)
constexpr double kR = 0.05;      // m, wheel radius
constexpr double kExact = 1e-9;

// Composite Simpson's rule for x and y of the centre over [a, b] with n (even) steps, given the
// centre speed v(t) and the heading theta(t) in closed form.
void simpsonXY(const std::function<double(double)>& v, const std::function<double(double)>& theta,
               double a, double b, int n, double* x, double* y) {
  const double h = (b - a) / n;
  double sx = 0.0, sy = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = a + i * h;
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sx += w * v(t) * std::cos(theta(t));
    sy += w * v(t) * std::sin(theta(t));
  }
  *x += sx * h / 3.0;
  *y += sy * h / 3.0;
}

// A wheel surface speed that is piecewise linear in time: knots (t_i, v_i), constant after the
// last knot. Its integral is exact (trapezoids).
struct PiecewiseLinear {
  std::vector<double> t;
  std::vector<double> v;

  double at(double time) const {
    if (time >= t.back()) return v.back();
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      if (time <= t[i + 1]) return v[i] + (v[i + 1] - v[i]) * (time - t[i]) / (t[i + 1] - t[i]);
    }
    return v.back();
  }
  double integral(double time) const {
    double sum = 0.0;
    for (std::size_t i = 0; i + 1 < t.size(); ++i) {
      if (time <= t[i]) return sum;
      const double end = std::min(time, t[i + 1]);
      sum += 0.5 * (v[i] + at(end)) * (end - t[i]);
    }
    if (time > t.back()) sum += v.back() * (time - t.back());
    return sum;
  }
};

// The reference pose at `time` of a robot starting at the origin with these wheel surface speeds:
// theta and s in closed form, x and y by Simpson on each smooth piece (1e5 steps each).
PathState reference(const PiecewiseLinear& right, const PiecewiseLinear& left, double time) {
  PathState p;
  p.theta = (right.integral(time) - left.integral(time)) / kTread;
  p.s = 0.5 * (right.integral(time) + left.integral(time));
  const auto v = [&](double t) { return 0.5 * (right.at(t) + left.at(t)); };
  const auto theta = [&](double t) { return (right.integral(t) - left.integral(t)) / kTread; };
  std::vector<double> cuts{0.0};
  for (const PiecewiseLinear* w : {&right, &left}) {
    for (double k : w->t) {
      if (k > 0.0 && k < time) cuts.push_back(k);
    }
  }
  cuts.push_back(time);
  std::sort(cuts.begin(), cuts.end());
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    if (cuts[i + 1] > cuts[i]) simpsonXY(v, theta, cuts[i], cuts[i + 1], 100000, &p.x, &p.y);
  }
  return p;
}

// Forwards to a simulator and records every successful reading (what the engine was told).
class RecordingDriver : public WheelInterface {
 public:
  explicit RecordingDriver(KinematicSimulator* sim) : sim_(sim) {}
  bool read(double time, WheelReading* reading, std::string* error) override {
    const bool ok = sim_->read(time, reading, error);
    if (ok) readings.push_back(*reading);
    return ok;
  }
  bool write(const WheelCommand& command, std::string* error) override {
    return sim_->write(command, error);
  }
  std::vector<WheelReading> readings;

 private:
  KinematicSimulator* sim_;
};

class OdometryTest : public ::testing::Test {
 protected:
  // Runs an engine on `driver` at 100 Hz to `end`, recording the status after each tick.
  void runEngine(WheelInterface* driver, const std::string& text, double end,
                 const LegParameters& params = LegParameters()) {
    engine_ = std::make_unique<LegEngine>(params, driver);
    ASSERT_TRUE(engine_->execute(text).success);
    statuses_.clear();
    times_.clear();
    for (int k = 0; k <= static_cast<int>(std::lround(end * params.control_rate)); ++k) {
      const double t = k / params.control_rate;
      engine_->tick(t);
      statuses_.push_back(engine_->status());
      times_.push_back(t);
    }
  }

  const LegVariables& statusAt(double t) const {
    for (std::size_t i = 0; i < times_.size(); ++i) {
      if (std::abs(times_[i] - t) < 1e-9) return statuses_[i];
    }
    ADD_FAILURE() << "no tick at " << t;
    return statuses_.front();
  }

  std::unique_ptr<LegEngine> engine_;
  std::vector<LegVariables> statuses_;
  std::vector<double> times_;
};

TEST_F(OdometryTest, IdealTransientWithBreakpointsInsidePeriodsEqualsSimpson) {
  // Joint profile (rad/s): left 4 t, right 9 t until 0.7373 s (inside the period [0.73, 0.74]);
  // then left 2.9492 - 3 (t - 0.7373), right 6.6357 + 2 (t - 0.7373) until 1.2373 s; then held at
  // left 1.4492, right 7.6357. Surface speeds are R times these.
  const double b1 = 0.7373, b2 = 1.2373;
  WheelCommand command;
  command.left_velocity = 1.4492;
  command.right_velocity = 7.6357;
  command.profile.push_back(segment(0.0, b1, 0.0, 0.0, 4.0, 9.0));
  command.profile.push_back(segment(b1, b2 - b1, 4.0 * b1, 9.0 * b1, -3.0, 2.0));
  const PiecewiseLinear left{{0.0, b1, b2}, {0.0, kR * 4.0 * b1, kR * 1.4492}};
  const PiecewiseLinear right{{0.0, b1, b2}, {0.0, kR * 9.0 * b1, kR * 7.6357}};

  KinematicSimulator sim(kTread, kR);
  std::string error;
  ASSERT_TRUE(sim.write(command, &error)) << error;
  Odometry odometry(kTread, kR);
  WheelReading reading;
  ASSERT_TRUE(sim.read(0.0, &reading, &error));
  odometry.reset(reading);
  PathState state;
  for (int k = 1; k <= 200; ++k) {
    const double t = k / 100.0;
    ASSERT_TRUE(sim.read(t, &reading, &error)) << error;
    state = odometry.integrate(state, reading, command.profile);
    if (k == 50 || k == 74 || k == 124 || k == 200) {
      const PathState expected = reference(right, left, t);
      EXPECT_NEAR(state.x, expected.x, kExact) << "t = " << t;
      EXPECT_NEAR(state.y, expected.y, kExact) << "t = " << t;
      EXPECT_NEAR(state.theta, expected.theta, kExact) << "t = " << t;
      EXPECT_NEAR(state.s, expected.s, kExact) << "t = " << t;
    }
  }
}

TEST_F(OdometryTest, EngineSynchronizedTurnTransientEqualsSimpson) {
  // turn with 0.5 in 0.3 from rest (synchronized): rts 0.408, lts 0.192, both arrive at
  // 0.408 / 0.5 = 0.816 s: VR = 0.5 t, VL = 0.192 / 0.816 t, then constant.
  KinematicSimulator sim(kTread, kR);
  runEngine(&sim, "turn with 0.5 in 0.3", 2.0);
  const PiecewiseLinear right{{0.0, 0.816}, {0.0, 0.408}};
  const PiecewiseLinear left{{0.0, 0.816}, {0.0, 0.192}};
  for (double t : {0.5, 0.81, 0.82, 2.0}) {
    const PathState expected = reference(right, left, t);
    const LegVariables& st = statusAt(t);
    EXPECT_NEAR(st.xx, expected.x, kExact) << "t = " << t;
    EXPECT_NEAR(st.yy, expected.y, kExact) << "t = " << t;
    EXPECT_NEAR(st.dd, expected.theta, kExact) << "t = " << t;
    EXPECT_NEAR(st.ss, expected.s, kExact) << "t = " << t;
    // The wheel speed ratio is constant (0.408 : 0.192), so this path is the r = 0.5 circle.
    EXPECT_NEAR(st.xx, 0.5 * std::sin(st.dd), kExact);
    EXPECT_NEAR(st.yy, 0.5 * (1.0 - std::cos(st.dd)), kExact);
  }
}

TEST_F(OdometryTest, EngineIndependentTurnTransientEqualsSimpson) {
  // Independent: each wheel at 0.5 m/s^2: VL = 0.5 t until 0.192 at 0.384 s, VR = 0.5 t until
  // 0.408 at 0.816 s. Not a circle: a trochoid while the ratio changes.
  LegParameters params;
  params.transient = TransientMode::kIndependent;
  KinematicSimulator sim(kTread, kR);
  runEngine(&sim, "turn with 0.5 in 0.3", 2.0, params);
  const PiecewiseLinear right{{0.0, 0.816}, {0.0, 0.408}};
  const PiecewiseLinear left{{0.0, 0.384}, {0.0, 0.192}};
  for (double t : {0.3, 0.6, 0.82, 2.0}) {
    const PathState expected = reference(right, left, t);
    const LegVariables& st = statusAt(t);
    EXPECT_NEAR(st.xx, expected.x, kExact) << "t = " << t;
    EXPECT_NEAR(st.yy, expected.y, kExact) << "t = " << t;
    EXPECT_NEAR(st.dd, expected.theta, kExact) << "t = " << t;
    EXPECT_NEAR(st.ss, expected.s, kExact) << "t = " << t;
  }
}

TEST_F(OdometryTest, LaggingQuantisedNoisyBaseIncrementsEqualEncoderReadings) {
  SimulatorOptions options;
  options.motor_time_constant = 0.05;
  options.encoder_ticks_per_rev = 4096;
  options.slip_noise = 0.01;
  options.seed = 7;
  KinematicSimulator sim(kTread, kR, options);
  RecordingDriver driver(&sim);
  runEngine(&driver,
            "gostraight in 0.3 until SSO = 0.5\n"
            "turn with 0.5 in 0.3 until DDO = 1\n"
            "spin in -0.2 until DDO = -1\n"
            "gostraight in -0.2 until SSO = -0.3 and stop",
            15.0);
  ASSERT_EQ(driver.readings.size(), statuses_.size());
  for (std::size_t k = 1; k < statuses_.size(); ++k) {
    const WheelReading& r0 = driver.readings[k - 1];
    const WheelReading& r1 = driver.readings[k];
    const double dr = r1.right_angle - r0.right_angle;
    const double dl = r1.left_angle - r0.left_angle;
    // SS += R (dphi_r + dphi_l) / 2, DD += R (dphi_r - dphi_l) / tread.
    EXPECT_NEAR(statuses_[k].ss - statuses_[k - 1].ss, kR * (dr + dl) / 2.0, kExact) << k;
    EXPECT_NEAR(statuses_[k].dd - statuses_[k - 1].dd, kR * (dr - dl) / kTread, kExact) << k;
    // VR, VL: the measured joint velocities times R.
    EXPECT_NEAR(statuses_[k].vr, kR * r1.right_velocity, kExact) << k;
    EXPECT_NEAR(statuses_[k].vl, kR * r1.left_velocity, kExact) << k;
  }
  const WheelReading& first = driver.readings.front();
  const WheelReading& last = driver.readings.back();
  const double phi_r = last.right_angle - first.right_angle;
  const double phi_l = last.left_angle - first.left_angle;
  EXPECT_NEAR(statuses_.back().ss, kR * (phi_r + phi_l) / 2.0, kExact);
  EXPECT_NEAR(statuses_.back().dd, kR * (phi_r - phi_l) / kTread, kExact);
  // The encoder readings really are quantised: whole multiples of 2 pi / 4096.
  const double tick = 2.0 * 3.14159265358979323846 / 4096;
  EXPECT_NEAR(std::remainder(last.right_angle, tick), 0.0, 1e-9);
  // And slip made the ground truth differ from what the encoders say (odometry cannot know it).
  EXPECT_GT(std::abs(sim.truePose().theta - statuses_.back().dd), 1e-6);
}

TEST_F(OdometryTest, OdometryClassIncrementsEqualNoisyEncoderReadings) {
  SimulatorOptions options;
  options.motor_time_constant = 0.05;
  options.encoder_ticks_per_rev = 4096;
  options.slip_noise = 0.01;
  options.seed = 7;
  KinematicSimulator sim(kTread, kR, options);
  // Accelerate both wheels (different rates) for 1 s, then hold.
  WheelCommand command;
  command.left_velocity = 2.0;
  command.right_velocity = 6.0;
  command.profile.push_back(segment(0.0, 1.0, 0.0, 0.0, 2.0, 6.0));
  std::string error;
  ASSERT_TRUE(sim.write(command, &error));
  Odometry odometry(kTread, kR);
  WheelReading previous;
  ASSERT_TRUE(sim.read(0.0, &previous, &error));
  odometry.reset(previous);
  PathState state;
  for (int k = 1; k <= 300; ++k) {
    WheelReading reading;
    ASSERT_TRUE(sim.read(k / 100.0, &reading, &error));
    const PathState next = odometry.integrate(state, reading, command.profile);
    const double dr = reading.right_angle - previous.right_angle;
    const double dl = reading.left_angle - previous.left_angle;
    EXPECT_NEAR(next.s - state.s, kR * (dr + dl) / 2.0, kExact) << k;
    EXPECT_NEAR(next.theta - state.theta, kR * (dr - dl) / kTread, kExact) << k;
    state = next;
    previous = reading;
  }
}

TEST_F(OdometryTest, RightRadiusErrorDriftsByHandPredictedArc) {
  // Right wheel 1 % large. The encoders turn alike (same set-points), so the odometry believes
  // a straight line: after 3 s of gostraight in 0.3, SS = 0.09 + 0.3 * 2.4 = 0.81, DD = 0. In
  // truth the right wheel travels 1.01 * 0.81 and the left 0.81 at every instant (a constant
  // ratio), so the robot follows an arc: s = 1.005 * 0.81, theta = 0.01 * 0.81 / 0.36,
  // curvature k = theta / s, x = sin(theta) / k, y = (1 - cos(theta)) / k.
  SimulatorOptions options;
  options.right_radius_error = 0.01;
  KinematicSimulator sim(kTread, kR, options);
  runEngine(&sim, "gostraight in 0.3", 3.0);
  const LegVariables& st = statuses_.back();
  const double s_odo = 0.81;
  EXPECT_NEAR(st.ss, s_odo, kExact);
  EXPECT_NEAR(st.dd, 0.0, kExact);
  EXPECT_NEAR(st.xx, s_odo, kExact);
  EXPECT_NEAR(st.yy, 0.0, kExact);
  const double s = 1.005 * s_odo;
  const double theta = 0.01 * s_odo / kTread;
  const double k = theta / s;
  EXPECT_NEAR(sim.truePose().s, s, kExact);
  EXPECT_NEAR(sim.truePose().theta, theta, kExact);
  EXPECT_NEAR(sim.truePose().x, std::sin(theta) / k, kExact);
  EXPECT_NEAR(sim.truePose().y, (1.0 - std::cos(theta)) / k, kExact);
  // The drift the odometry cannot see: about 1.1 cm sideways after 81 cm.
  EXPECT_NEAR(sim.truePose().y - st.yy, (1.0 - std::cos(theta)) / k, kExact);
}

TEST_F(OdometryTest, LeftRadiusErrorMakesSpinWanderByHandPredictedCircle) {
  // Left wheel 2 % small. spin in 0.2 for 2 s: each wheel's surface travel per the encoders is
  // 0.2^2 / (2 * 0.5) + 0.2 * 1.6 = 0.36 m (right forward, left backward), so the odometry says
  // DD = 2 * 0.36 / 0.36 = 2 rad, SS = 0, XX = YY = 0. In truth: right 0.36, left -0.98 * 0.36:
  // theta = 1.98 * 0.36 / 0.36 = 1.98, s = 0.02 * 0.36 / 2 = 0.0036, on a circle of radius
  // s / theta (constant ratio): x = rho sin(theta), y = rho (1 - cos(theta)).
  SimulatorOptions options;
  options.left_radius_error = -0.02;
  KinematicSimulator sim(kTread, kR, options);
  runEngine(&sim, "spin in 0.2", 2.0);
  const LegVariables& st = statuses_.back();
  EXPECT_NEAR(st.dd, 2.0, kExact);
  EXPECT_NEAR(st.ss, 0.0, kExact);
  EXPECT_NEAR(st.xx, 0.0, kExact);
  EXPECT_NEAR(st.yy, 0.0, kExact);
  const double theta = 1.98;
  const double s = 0.0036;
  const double rho = s / theta;
  EXPECT_NEAR(sim.truePose().theta, theta, kExact);
  EXPECT_NEAR(sim.truePose().s, s, kExact);
  EXPECT_NEAR(sim.truePose().x, rho * std::sin(theta), kExact);
  EXPECT_NEAR(sim.truePose().y, rho * (1.0 - std::cos(theta)), kExact);
}

}  // namespace
}  // namespace core
}  // namespace yamabico_leg
