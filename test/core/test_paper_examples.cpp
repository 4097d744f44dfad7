// The command sequences of the paper's section 2.3 and its Fig. 5, run through the engine and the
// ideal simulator at 50 Hz and at 1 kHz. Expected values are derived by hand below: transient
// durations from the wheel speed changes and the acceleration, distances and angles of linear
// speed ramps as (start + end) / 2 * duration, and positions by an independent composite-Simpson
// integration of the hand-derived wheel speed profile.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "yamabico_leg/core/kinematic_simulator.h"
#include "yamabico_leg/core/leg_engine.h"

namespace yamabico_leg {
namespace core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTread = 0.36;  // m; the paper's dt = 0.18
constexpr double kHalfTread = kTread / 2.0;
constexpr double kAcceleration = 0.5;  // m/s^2
constexpr double kValueTolerance = 1e-9;
constexpr double kPoseTolerance = 1e-6;

// One phase of the reference profile: both wheel speeds change linearly from (vr0, vl0) to
// (vr1, vl1) in `duration` seconds (a constant-speed phase has equal ends).
struct Phase {
  double duration;
  double vr0, vl0, vr1, vl1;
};

struct Pose {
  double t = 0.0, x = 0.0, y = 0.0, theta = 0.0, s = 0.0;
};

// Reference kinematics, independent of the code under test: theta and s of a linear ramp in
// closed form, x and y by composite Simpson with 4000 intervals per phase.
Pose integrate(Pose p, const Phase& ph) {
  const double T = ph.duration;
  const double w0 = (ph.vr0 - ph.vl0) / kTread, w1 = (ph.vr1 - ph.vl1) / kTread;
  const double v0 = (ph.vr0 + ph.vl0) / 2.0, v1 = (ph.vr1 + ph.vl1) / 2.0;
  auto theta = [&](double t) { return p.theta + w0 * t + (w1 - w0) / (2.0 * T) * t * t; };
  auto speed = [&](double t) { return v0 + (v1 - v0) * t / T; };
  const int n = 4000;
  const double h = T / n;
  double sx = 0.0, sy = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double t = i * h;
    const double weight = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sx += weight * speed(t) * std::cos(theta(t));
    sy += weight * speed(t) * std::sin(theta(t));
  }
  Pose out;
  out.t = p.t + T;
  out.x = p.x + sx * h / 3.0;
  out.y = p.y + sy * h / 3.0;
  out.theta = p.theta + (w0 + w1) / 2.0 * T;
  out.s = p.s + (v0 + v1) / 2.0 * T;
  return out;
}

Pose integrateAll(const std::vector<Phase>& phases) {
  Pose p;
  for (const Phase& ph : phases) p = integrate(p, ph);
  return p;
}

class PaperExamplesTest : public ::testing::TestWithParam<double> {
 protected:
  // Runs `text` from rest at the origin until every command has its final reply and the robot
  // rests; returns the TERMINATED replies by command id.
  std::map<uint32_t, Reply> run(const std::string& text) {
    LegParameters p;
    p.tread = kTread;
    p.acceleration = kAcceleration;
    p.control_rate = GetParam();
    KinematicSimulator simulator(p.tread, p.wheel_radius);
    LegEngine engine(p, &simulator);
    const ExecuteResult accepted = engine.execute(text);
    EXPECT_TRUE(accepted.success) << accepted.message;
    std::map<uint32_t, Reply> terminated;
    const double period = 1.0 / p.control_rate;
    for (long k = 0; k < static_cast<long>(120.0 * p.control_rate); ++k) {
      engine.tick(k * period);
      for (const Reply& r : engine.takeReplies()) {
        if (r.kind == Reply::Kind::kTerminated) terminated[r.command_id] = r;
        EXPECT_NE(r.kind, Reply::Kind::kAborted);
        EXPECT_NE(r.kind, Reply::Kind::kError);
      }
      if (k > 0 && !engine.busy() && engine.atRest()) break;
    }
    EXPECT_FALSE(engine.busy());
    final_status_ = engine.status();
    true_pose_ = simulator.truePose();
    EXPECT_EQ(terminated.size(), accepted.ids.size());
    return terminated;
  }

  static void expectPose(const Reply& r, const Pose& p, const std::string& what) {
    SCOPED_TRACE(what);
    EXPECT_NEAR(r.time, p.t, 1e-8);
    EXPECT_NEAR(r.status.xx, p.x, kPoseTolerance);
    EXPECT_NEAR(r.status.yy, p.y, kPoseTolerance);
    EXPECT_NEAR(r.status.dd, p.theta, kValueTolerance);
    EXPECT_NEAR(r.status.ss, p.s, kValueTolerance);
  }

  LegVariables final_status_;
  PathState true_pose_;
};

// Paper 2.3 (1): "gostraight in v until l - l_d; gostraight in 0 until speed = 0", l_d the braking
// distance v^2 / (2a).
TEST_P(PaperExamplesTest, MovingStraightOneStopsAtTheDestination) {
  const double v = 0.4, l = 2.0;
  const double ld = v * v / (2.0 * kAcceleration);  // 0.16 m
  auto t = run("gostraight in 0.4 until SSO = 2.0 - 0.16\n gostraight in 0 until speed = 0");
  ASSERT_EQ(t.size(), 2u);
  // Accelerate 0.8 s over 0.16 m, cruise (1.84 - 0.16) / 0.4 = 4.2 s: ends at t = 5.0 s.
  EXPECT_NEAR(t[1].status.sso, l - ld, kValueTolerance);
  EXPECT_NEAR(t[1].time, 5.0, 1e-9);
  EXPECT_NEAR(t[1].status.xx, l - ld, kValueTolerance);
  EXPECT_NEAR(t[1].status.vr, v, kValueTolerance);
  // Brake 0.8 s over l_d: at rest at exactly l, t = 5.8 s.
  EXPECT_NEAR(t[2].time, 5.8, 1e-9);
  EXPECT_NEAR(t[2].status.ss, l, kValueTolerance);
  EXPECT_NEAR(t[2].status.xx, l, kValueTolerance);
  EXPECT_NEAR(t[2].status.yy, 0.0, kValueTolerance);
  EXPECT_NEAR(t[2].status.vr, 0.0, kValueTolerance);
  EXPECT_NEAR(t[2].status.vl, 0.0, kValueTolerance);
  EXPECT_EQ(t[2].detail, "speed = 0");
}

// Paper 2.3 (2): slow to v0 before the destination, then stop.
TEST_P(PaperExamplesTest, MovingStraightTwoSlowsDownThenStops) {
  auto t =
      run("gostraight in 0.5 until SSO = 1.2;"
          "gostraight in 0.1 until SSO = 2.0 - 1.2 - 0.01;"  // l - l1 - l_d, l_d = 0.1^2 / (2 a)
          "gostraight in 0 until speed = 0");
  ASSERT_EQ(t.size(), 3u);
  // 1: 1 s ramp over 0.25 m, 0.95 m at 0.5 m/s (1.9 s): t = 2.9 s.
  EXPECT_NEAR(t[1].time, 2.9, 1e-9);
  EXPECT_NEAR(t[1].status.sso, 1.2, kValueTolerance);
  // 2: 0.8 s ramp 0.5 -> 0.1 over 0.24 m, then 0.55 m at 0.1 m/s (5.5 s): t = 9.2 s.
  EXPECT_NEAR(t[2].time, 9.2, 1e-9);
  EXPECT_NEAR(t[2].status.sso, 0.79, kValueTolerance);
  EXPECT_NEAR(t[2].status.ss, 1.99, kValueTolerance);
  // 3: 0.2 s ramp over 0.01 m: at rest at exactly 2.0 m.
  EXPECT_NEAR(t[3].time, 9.4, 1e-9);
  EXPECT_NEAR(t[3].status.ss, 2.0, kValueTolerance);
  EXPECT_NEAR(t[3].status.xx, 2.0, kValueTolerance);
}

// Paper 2.3 (3): "spin in v2 until DDO = theta - theta_d; spin in 0 until speed = 0".
TEST_P(PaperExamplesTest, ChangingTheDirectionRevolvesByTheAngle) {
  // Spin at 0.3 m/s: yaw rate 2 * 0.3 / 0.36 = 5/3 rad/s, reached in 0.6 s; the stop takes 0.6 s
  // and turns (5/3) * 0.6 / 2 = 0.5 rad = theta_d.
  auto t = run("spin in 0.3 until DDO = pi/2 - 0.5; spin in 0 until speed = 0");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_NEAR(t[1].status.ddo, kPi / 2 - 0.5, kValueTolerance);
  EXPECT_NEAR(t[1].time, 0.6 + (kPi / 2 - 1.0) / (5.0 / 3.0), 1e-9);
  EXPECT_NEAR(t[1].status.vr, 0.3, kValueTolerance);
  EXPECT_NEAR(t[1].status.vl, -0.3, kValueTolerance);
  EXPECT_NEAR(t[2].status.dd, kPi / 2, kValueTolerance);
  EXPECT_NEAR(t[2].status.vr, 0.0, kValueTolerance);
  // A spin moves neither the centre nor the odometer.
  for (const Reply* r : {&t[1], &t[2]}) {
    EXPECT_NEAR(r->status.xx, 0.0, kValueTolerance);
    EXPECT_NEAR(r->status.yy, 0.0, kValueTolerance);
    EXPECT_NEAR(r->status.ss, 0.0, kValueTolerance);
  }
}

// Wheel speed targets of "turn with r in v" (paper 2.2.1 (2)).
double rightTarget(double r, double v) { return (r + kHalfTread) / r * v; }
double leftTarget(double r, double v) { return (r - kHalfTread) / r * v; }

// Paper 2.3 (4): "turn with r in v until DDO = dtheta/2; gostraight in v until ...".
TEST_P(PaperExamplesTest, ModificationOfTheWalkingDirection) {
  auto t =
      run("gostraight in 0.3 until SSO = 0.5; turn with 0.5 in 0.3 until DDO = 10deg;"
          "gostraight in 0.3 until SSO = 1.0; gostraight in 0 until speed = 0");
  ASSERT_EQ(t.size(), 4u);
  const double v = 0.3, r = 0.5;
  const double vr = rightTarget(r, v), vl = leftTarget(r, v);  // 0.408, 0.192
  const double ramp = (vr - v) / kAcceleration;                // 0.216 s
  const double w = v / r;                                      // 0.6 rad/s
  const double ramp_turn = w * ramp / 2.0;                     // 0.0648 rad per ramp
  const double d = 10.0 * kPi / 180.0;
  std::vector<Phase> phases{{0.6, 0, 0, v, v}, {(0.5 - 0.09) / v, v, v, v, v}};
  Pose p1 = integrateAll(phases);
  phases.push_back({ramp, v, v, vr, vl});
  phases.push_back({(d - ramp_turn) / w, vr, vl, vr, vl});
  Pose p2 = integrateAll(phases);
  // The centre keeps v through both transients, so SSO grows at v: 1.0 m takes 1/v s.
  phases.push_back({ramp, vr, vl, v, v});
  phases.push_back({1.0 / v - ramp, v, v, v, v});
  Pose p3 = integrateAll(phases);
  phases.push_back({0.6, v, v, 0, 0});
  Pose p4 = integrateAll(phases);
  expectPose(t[1], p1, "gostraight");
  expectPose(t[2], p2, "turn");
  EXPECT_NEAR(t[2].status.ddo, d, kValueTolerance);
  expectPose(t[3], p3, "gostraight after the turn");
  EXPECT_NEAR(t[3].status.dd, d + ramp_turn, kValueTolerance);  // the ramp out adds its share
  EXPECT_NEAR(t[3].status.sso, 1.0, kValueTolerance);
  expectPose(t[4], p4, "stop");
}

// Paper 2.3 (5): changing lane with two opposite turns, each ended by STR.
TEST_P(PaperExamplesTest, ChangingLaneEndsParallelToTheStart) {
  auto t =
      run("gostraight in 0.3 until SSO = 0.5\n"
          "turn with 0.5 in 0.3 until DDO = 15deg\n"
          "gostraight in 0.3 until STR\n"
          "turn with -0.5 in 0.3 until DDO = -15deg\n"
          "gostraight in 0.3 until STR\n"
          "gostraight in 0.3 until SSO = 0.5\n"
          "gostraight in 0 until speed = 0\n");
  ASSERT_EQ(t.size(), 7u);
  const double v = 0.3, r = 0.5, d = 15.0 * kPi / 180.0;
  const double vr = rightTarget(r, v), vl = leftTarget(r, v);
  const double ramp = (vr - v) / kAcceleration, w = v / r, ramp_turn = w * ramp / 2.0;
  std::vector<Phase> ph{{0.6, 0, 0, v, v}, {(0.5 - 0.09) / v, v, v, v, v}};
  ph.push_back({ramp, v, v, vr, vl});
  ph.push_back({(d - ramp_turn) / w, vr, vl, vr, vl});
  const Pose p2 = integrateAll(ph);
  ph.push_back({ramp, vr, vl, v, v});  // STR at the end of the ramp out
  const Pose p3 = integrateAll(ph);
  ph.push_back({ramp, v, v, vl, vr});  // right turn: the wheels swap roles
  ph.push_back({(d - ramp_turn) / w, vl, vr, vl, vr});
  const Pose p4 = integrateAll(ph);
  ph.push_back({ramp, vl, vr, v, v});
  const Pose p5 = integrateAll(ph);
  expectPose(t[2], p2, "left turn");
  EXPECT_NEAR(t[2].status.ddo, d, kValueTolerance);
  // STR holds once |VR - VL| <= 1e-9, i.e. 1e-9 m/s before the ramp's end (1e-9 s earlier here).
  EXPECT_NEAR(t[3].time, p3.t, 1e-8);
  EXPECT_LE(std::abs(t[3].status.vr - t[3].status.vl), 1e-9);
  EXPECT_NEAR(t[3].status.dd, d + ramp_turn, kValueTolerance);
  EXPECT_NEAR(t[3].status.xx, p3.x, kPoseTolerance);
  EXPECT_NEAR(t[3].status.yy, p3.y, kPoseTolerance);
  EXPECT_NEAR(t[4].status.ddo, -d, kValueTolerance);
  EXPECT_NEAR(t[4].status.xx, p4.x, kPoseTolerance);
  EXPECT_NEAR(t[4].status.yy, p4.y, kPoseTolerance);
  // Back to the original heading: the two turns cancel exactly.
  EXPECT_NEAR(t[5].status.dd, 0.0, kValueTolerance);
  EXPECT_NEAR(t[5].status.xx, p5.x, kPoseTolerance);
  EXPECT_NEAR(t[5].status.yy, p5.y, kPoseTolerance);
  EXPECT_GT(t[5].status.yy, 0.05);  // the new lane is to the left
  EXPECT_NEAR(final_status_.dd, 0.0, kValueTolerance);
}

// Paper Fig. 5: gostraight; turn with r1 in v0; turn with -r2 in v1 (the second turn's transient
// still raises DD for a while: the side-of-start rule keeps it running, doc/contract.md 4.4).
TEST_P(PaperExamplesTest, FigureFiveSequence) {
  auto t =
      run("gostraight in 0.3 until SSO = 0.5; turn with 0.6 in 0.3 until DDO = 60deg;"
          "turn with -0.4 in 0.2 until DDO = -90deg; gostraight in 0 until speed = 0");
  ASSERT_EQ(t.size(), 4u);
  const double v0 = 0.3, v1 = 0.2;
  const double r1r = rightTarget(0.6, v0), r1l = leftTarget(0.6, v0);    // 0.39, 0.21
  const double r2r = rightTarget(-0.4, v1), r2l = leftTarget(-0.4, v1);  // 0.11, 0.29
  const double ramp1 = (r1r - v0) / kAcceleration;                       // 0.18 s
  const double w1 = v0 / 0.6;                                            // 0.5 rad/s
  // Turn 2's transient: the right wheel changes most (0.39 -> 0.11), 0.56 s; the yaw rate goes
  // linearly from +0.5 to -0.5 rad/s, so the transient's net turn is 0 (DD rises 0.07 then falls).
  const double ramp2 = (r1r - r2r) / kAcceleration;
  EXPECT_NEAR(ramp2, 0.56, 1e-12);
  const double w2 = (r2r - r2l) / kTread;  // -0.5 rad/s
  std::vector<Phase> ph{{0.6, 0, 0, v0, v0}, {(0.5 - 0.09) / v0, v0, v0, v0, v0}};
  const Pose p1 = integrateAll(ph);
  ph.push_back({ramp1, v0, v0, r1r, r1l});
  ph.push_back({(kPi / 3 - w1 * ramp1 / 2) / w1, r1r, r1l, r1r, r1l});
  const Pose p2 = integrateAll(ph);
  ph.push_back({ramp2, r1r, r1l, r2r, r2l});
  ph.push_back({(kPi / 2) / -w2, r2r, r2l, r2r, r2l});
  const Pose p3 = integrateAll(ph);
  ph.push_back({r2l / kAcceleration, r2r, r2l, 0, 0});  // the left wheel has more to lose
  const Pose p4 = integrateAll(ph);
  expectPose(t[1], p1, "gostraight");
  expectPose(t[2], p2, "left turn");
  EXPECT_NEAR(t[2].status.ddo, kPi / 3, kValueTolerance);
  expectPose(t[3], p3, "right turn");
  EXPECT_NEAR(t[3].status.ddo, -kPi / 2, kValueTolerance);
  EXPECT_NEAR(t[3].status.dd, kPi / 3 - kPi / 2, kValueTolerance);
  expectPose(t[4], p4, "stop");
  EXPECT_NEAR(t[4].status.dd, kPi / 3 - kPi / 2 - 0.5 * 0.58 / 2, kValueTolerance);
  // The simulator's ground truth agrees with the odometry of the ideal base.
  EXPECT_NEAR(true_pose_.x, final_status_.xx, kPoseTolerance);
  EXPECT_NEAR(true_pose_.y, final_status_.yy, kPoseTolerance);
  EXPECT_NEAR(true_pose_.theta, final_status_.dd, kValueTolerance);
}

INSTANTIATE_TEST_SUITE_P(ControlRates, PaperExamplesTest, ::testing::Values(50.0, 1000.0),
                         [](const ::testing::TestParamInfo<double>& info) {
                           return std::to_string(static_cast<int>(info.param)) + "Hz";
                         });

}  // namespace
}  // namespace core
}  // namespace yamabico_leg
