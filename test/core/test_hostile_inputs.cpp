// Hostile inputs to the core (doc/contract.md 8, robustness): values that are finite but overflow,
// intervals too small for the control rate, `and stop` aimed behind the motion, coordinates so
// large that offsets lose their precision. The expected values are derived by hand in the
// comments.
//
// Defaults (LegParameters): tread 0.36 m, max_wheel_speed 1 m/s, acceleration a = 0.5 m/s^2,
// synchronized transients, 100 Hz.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "engine_test_fixture.h"

namespace yamabico_leg {
namespace core {
namespace {

using Kind = Reply::Kind;

// Run fresh and from a year's offsets (kYearStart): every hostile input is as harmless there.
class HostileInputTest : public EngineTestFixture,
                         public ::testing::WithParamInterface<EngineStart> {
 protected:
  void SetUp() override {
    start_ = GetParam();
    build();
  }

  // How exactly a value holds: the contract's 1e-9, at a year too (SS and DD are held as a base
  // and an offset, doc/architecture.md "Coordinates at a long life").
  double exact() const { return 1e-9; }
  // SS since tick 0.
  double travelled() const { return engine_->status().ss - start_.ss; }

  // Every status value stays finite, whatever the input.
  void afterTick(double t) override {
    const LegVariables& s = engine_->status();
    for (double v : {s.xx, s.yy, s.dd, s.ss, s.xxo, s.yyo, s.ddo, s.sso, s.vr, s.vl}) {
      ASSERT_TRUE(std::isfinite(v)) << "non-finite status at t = " << t;
    }
  }

  int count(Kind kind) const { return static_cast<int>(all(kind).size()); }

  const Reply* find(Kind kind, uint32_t id) const {
    for (const Reply& r : replies_) {
      if (r.kind == kind && r.command_id == id) return &r;
    }
    return nullptr;
  }

  // A rejected text: an error that says what, nothing accepted, nothing moving.
  void expectRejected(const std::string& text, const std::string& mentions) {
    const int accepted_before = count(Kind::kAccepted);
    const ExecuteResult r = exec(text);
    EXPECT_FALSE(r.success) << text;
    EXPECT_NE(r.message.find(mentions), std::string::npos)
        << "'" << text << "' error: '" << r.message << "' should mention '" << mentions << "'";
    EXPECT_TRUE(r.ids.empty()) << text;
    EXPECT_EQ(count(Kind::kAccepted), accepted_before) << text;
  }
};

// Reproducer: `set (SSI, 1e-8); gostraight in 0.4 until SSO = 5 cm and stop` at 100 Hz never ended
// (the per-tick event cap cut the wheel profile; 14.8 M SIGNAL lines in 3 s). An interval too
// small for the rate may be rejected or its signals coalesced, but the motion must be exact: from
// rest, 0.05 m with `and stop` at a = 0.5 is a triangle profile (0.05 < 0.4^2 / a = 0.32 m, the
// ramps' distance): peak speed sqrt(a * 0.05) = 0.1581 m/s at t = sqrt(0.05 / a) = 0.3162 s, rest
// at 2 * 0.3162 = 0.6325 s after the start.
TEST_P(HostileInputTest, IntervalTooSmallForTheRateNeverTruncatesTheMotion) {
  const ExecuteResult r = exec("set (SSI, 1e-8); gostraight in 0.4 until SSO = 5 cm and stop");
  if (!r.success) {
    // Rejected whole: it names the interval and nothing runs.
    EXPECT_NE(r.message.find("SSI"), std::string::npos) << r.message;
    EXPECT_EQ(count(Kind::kAccepted), 0);
    for (int i = 0; i < 100; ++i) tickOnce();
    EXPECT_EQ(travelled(), 0.0);
    return;
  }
  ASSERT_EQ(r.ids.size(), 1u);
  ASSERT_TRUE(runUntilIdle(5.0)) << "the command never ended";
  const Reply* started = find(Kind::kStarted, r.ids[0]);
  const Reply* done = find(Kind::kTerminated, r.ids[0]);
  ASSERT_NE(started, nullptr);
  ASSERT_NE(done, nullptr);
  EXPECT_NEAR(done->status.sso, 0.05, exact());
  EXPECT_NEAR(done->time - started->time, 2.0 * std::sqrt(0.05 / 0.5), 1e-5);
  EXPECT_NEAR(done->status.vr, 0.0, 1e-9);
  // Coalesced signals: at most a bounded number of replies, never one per 1e-8 m.
  EXPECT_LT(count(Kind::kSignal), 100000);
}

// A finite speed or radius whose wheel targets overflow: rts = (r + 0.18) / r * v.
// turn with 0.1 in 1e308: rts = 2.8e308 = inf; turn with 1e-310 in 0.3: (0.18 / 1e-310) * 0.3 =
// inf. Rejected at once, and the command already executing is untouched (not ABORTED as a
// "driver fault").
TEST_P(HostileInputTest, TargetsThatWouldOverflowAreRejectedWithoutTouchingTheRunningCommand) {
  const ExecuteResult first = exec("gostraight in 0.2");
  ASSERT_TRUE(first.success);
  for (int i = 0; i < 50; ++i) tickOnce();
  expectRejected("turn with 0.1 in 1e308", "speed");
  expectRejected("turn with 1e-310 in 0.3", "radius");
  MotionCommand c;
  c.operation = Operation::kTurn;
  c.radius = 0.1;
  c.speed = 1e308;
  const ExecuteResult structured = engine_->execute(c);
  collect();
  EXPECT_FALSE(structured.success);
  for (int i = 0; i < 50; ++i) tickOnce();
  EXPECT_EQ(count(Kind::kAborted), 0);
  EXPECT_EQ(engine_->status().command_id, first.ids[0]);
  // 0.2 m/s reached after 0.4 s; at t = 0.99 s: 0.04 + 0.2 * 0.59 = 0.158 m.
  EXPECT_NEAR(travelled(), 0.04 + 0.2 * 0.59, exact());
}

// `and stop` with the target behind the motion can never end (the robot drives away from it).
TEST_P(HostileInputTest, AndStopWithTheTargetBehindTheMotionIsAnError) {
  expectRejected("gostraight in -0.3 until SSO = 1 and stop", "and stop");
  expectRejected("gostraight in 0.3 until SSO = -1 and stop", "and stop");
  // spin in 0.5: right wheel forward, counter-clockwise, DD increases.
  expectRejected("spin in 0.5 until DDO = -1 and stop", "and stop");
  // turn with -0.5 (right) in 0.3 forward: DD decreases, SS increases.
  expectRejected("turn with -0.5 in 0.3 until DDO = 1 and stop", "and stop");
  expectRejected("turn with -0.5 in 0.3 until SSO = -1 and stop", "and stop");
  // The same aimed ahead is fine: backward 0.1 m from rest (triangle: 0.1 < 0.3^2 / 0.5).
  const ExecuteResult ok = exec("gostraight in -0.3 until SSO = -0.1 and stop");
  ASSERT_TRUE(ok.success) << ok.message;
  ASSERT_TRUE(runUntilIdle(5.0));
  const Reply* done = find(Kind::kTerminated, ok.ids[0]);
  ASSERT_NE(done, nullptr);
  EXPECT_NEAR(done->status.sso, -0.1, exact());
}

// The first positive turn phi of a left turn from heading theta0 (radius 1) at which XXO =
// sin(theta0 + phi) - sin(theta0) reaches `xxo`: the circle's geometry, by hand.
double firstTurnReaching(double theta0, double xxo) {
  const double target = std::sin(theta0) + xxo;
  double best = HUGE_VAL;
  for (double at : {std::asin(target), M_PI - std::asin(target)}) {
    double phi = std::fmod(at - theta0, 2.0 * M_PI);
    if (phi <= 0.0) phi += 2.0 * M_PI;
    best = std::min(best, phi);
  }
  return best;
}

// Reproducer: `update (SS, 1e15)` then `turn with 1 in 0.3 until XXO = 0.5` never ended (absolute
// SS in the arithmetic). A coordinate that large is out of range, or the offsets stay exact.
// turn with 1 in 0.3 from heading theta0: XXO = sin(theta0 + DDO) - sin(theta0) reaches 0.5 at
// DDO = pi / 6 from heading 0; from the year's heading (1e7 rad, 2.7075 rad modulo 2 pi) at
// DDO = 4.7451 rad.
TEST_P(HostileInputTest, HugeCoordinatesAreRejectedOrKeepOffsetsExact) {
  for (const char* update : {"update (SS, 1e15)", "update (XX, 1e15)", "update (DD, 1e15)"}) {
    SCOPED_TRACE(update);
    build();
    const ExecuteResult u = exec(update);
    const ExecuteResult r = exec("turn with 1 in 0.3 until XXO = 0.5");
    ASSERT_TRUE(r.success) << r.message;
    if (!u.success) {
      EXPECT_NE(u.message.find("range"), std::string::npos) << u.message;
    }
    ASSERT_TRUE(runUntilIdle(30.0) || find(Kind::kTerminated, r.ids[0]) != nullptr)
        << "the turn never ended";
    const Reply* done = find(Kind::kTerminated, r.ids[0]);
    ASSERT_NE(done, nullptr);
    EXPECT_NEAR(done->status.xxo, 0.5, 1e-9);
    // Every update here is out of range: the turn starts at the start's heading.
    EXPECT_NEAR(done->status.ddo, firstTurnReaching(start_.dd, 0.5), 1e-3);
  }
}

// The largest coordinates that are accepted keep the offsets exact to the contract's 1e-9.
TEST_P(HostileInputTest, LargestAcceptedCoordinateKeepsConditionsExact) {
  ASSERT_TRUE(exec("update (SS, 1e6); update (XX, -1e6); update (DD, 1e6)").success);
  const ExecuteResult r = exec("gostraight in 0.3 until SSO = 0.5");
  ASSERT_TRUE(r.success) << r.message;
  for (int i = 0; i < 400 && !find(Kind::kTerminated, r.ids[0]); ++i) tickOnce();
  const Reply* done = find(Kind::kTerminated, r.ids[0]);
  ASSERT_NE(done, nullptr);
  EXPECT_NEAR(done->status.sso, 0.5, 1e-9);
}

// A 1 MB tag copied into every reply about its command would stall the node's control loop.
// At most 256 bytes are accepted; the reply echoes the tag whole. The ERROR of a
// longer one does not echo it (doc/contract.md 8 "Sizes"): its tag is empty, its detail the size.
TEST_P(HostileInputTest, TagsAreBoundedTo256Bytes) {
  MotionCommand c;
  c.speed = 0.1;
  c.tag = std::string(257, 'x');
  ExecuteResult r = engine_->execute(c);
  collect();
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("256"), std::string::npos) << r.message;
  ASSERT_EQ(count(Kind::kError), 1);
  EXPECT_EQ(replies_.back().tag, "");
  EXPECT_EQ(replies_.back().detail, "tag must be at most 256 bytes, got 257");
  c.tag = std::string(1 << 20, 'x');
  EXPECT_FALSE(engine_->execute(c).success);
  collect();
  EXPECT_EQ(replies_.back().tag, "");
  EXPECT_EQ(replies_.back().detail, "tag must be at most 256 bytes, got 1048576");
  c.tag = std::string(256, 'y');
  r = engine_->execute(c);
  collect();
  ASSERT_TRUE(r.success) << r.message;
  tickOnce();
  const Reply* started = find(Kind::kStarted, r.ids[0]);
  ASSERT_NE(started, nullptr);
  EXPECT_EQ(started->tag, std::string(256, 'y'));
  EXPECT_EQ(count(Kind::kAccepted), 1);
}

// The smallest intervals the rate allows (doc/semantics.md, interval signals), by hand: SSI
// 1 m/s * 0.01 s / 100 = 1e-4 m; DDI (2 * 1 / 0.36) rad/s * 0.01 s / 100 = 5.5556e-4 rad. Below
// them the whole text is rejected, naming the interval, the value and the minimum.
TEST_P(HostileInputTest, IntervalsBelowTheRatesMinimumRejectTheWholeText) {
  expectRejected("gostraight in 0.1; set (DDI, 5e-4)", "DDI");
  expectRejected("gostraight in 0.1; set (DDI, 5e-4)", "at least 0.000555555555");
  expectRejected("set (SSI, 9.9e-5); gostraight in 0.1", "at least 0.0001");
  expectRejected("set (SSI, 9.9e-5); gostraight in 0.1", "9.9e-05");
  EXPECT_FALSE(engine_->busy());
  EXPECT_TRUE(exec("set (SSI, 1e-4); set (DDI, 5.6e-4)").success);
}

// A command whose whole transient is shorter than the instant the tick releases (1e-12 s) starts
// and ends within the tick: from rest to 1e-13 m/s at a = 0.5 takes 2e-13 s, so `until CNS` ends
// it then. Its STARTED and TERMINATED replies come out with the tick, so the tick's status must
// say that nothing executes (the fuzzer's invariant idle-status: "status command_id 2, the
// replies say 0 executes").
TEST_P(HostileInputTest, ACommandEndingWithinTheTickInstantIsNotTheTicksStatus) {
  tickOnce();
  const ExecuteResult r = exec("gostraight in 1e-13 until CNS");
  ASSERT_TRUE(r.success) << r.message;
  tickOnce();
  ASSERT_NE(find(Kind::kStarted, r.ids[0]), nullptr);
  ASSERT_NE(find(Kind::kTerminated, r.ids[0]), nullptr);
  EXPECT_EQ(engine_->status().command_id, 0u);
  EXPECT_EQ(engine_->status().queued, 0u);
}

// An absolute `and stop` target behind the motion is found when the command starts: SS = 5
// already, moving forward to SS = 1 can never be reached. The command is ABORTED with
// "behind the motion", the queue CANCELLED, and the leg idles at rest.
TEST_P(HostileInputTest, AnAbsoluteAndStopTargetBehindTheMotionAbortsAtTheStart) {
  tickOnce();
  ASSERT_TRUE(exec("update (SS, 5)").success);
  const ExecuteResult r = exec("gostraight in 0.3 until SS = 1 and stop; gostraight in 0.2");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.ids.size(), 2u);
  ASSERT_TRUE(runUntilIdle(2.0)) << "the command never ended";
  const Reply* aborted = find(Kind::kAborted, r.ids[0]);
  ASSERT_NE(aborted, nullptr);
  EXPECT_NE(aborted->detail.find("and stop"), std::string::npos) << aborted->detail;
  EXPECT_NE(aborted->detail.find("behind the motion"), std::string::npos) << aborted->detail;
  EXPECT_NE(find(Kind::kCancelled, r.ids[1]), nullptr);
  EXPECT_EQ(find(Kind::kStarted, r.ids[1]), nullptr);
  // Aborted at its start from rest: it never moved.
  EXPECT_NEAR(engine_->status().ss, 5.0, 1e-12);
}

// Sizes (doc/contract.md 8): a name from the sender is echoed cut to 64 characters, with "..."
// and its full length; other bytes as \\xNN; a detail at most 1024 bytes plus the marker.
TEST(SizeBounds, ShownNameCutAt64CharactersWithItsLength) {
  EXPECT_EQ(shownName("SSO"), "SSO");
  EXPECT_EQ(shownName(std::string(64, 'a')), std::string(64, 'a'));
  EXPECT_EQ(shownName(std::string(65, 'a')), std::string(64, 'a') + "... (65 bytes)");
  EXPECT_EQ(shownName(std::string(1 << 20, 'b')), std::string(64, 'b') + "... (1048576 bytes)");
  EXPECT_EQ(shownName(std::string("a\nb\xff", 4)), "a\\x0ab\\xff");
  EXPECT_EQ(boundedDetail(std::string(1024, 'd')), std::string(1024, 'd'));
  EXPECT_EQ(boundedDetail(std::string(5000, 'd')), std::string(1024, 'd') + "... (5000 bytes)");
  const Reply r = makeReply(Kind::kError, 0.0, LegVariables(), 0, std::string(257, 't'),
                            std::string(3000, 'e'));
  EXPECT_EQ(r.tag, "");
  EXPECT_EQ(r.detail, std::string(1024, 'e') + "... (3000 bytes)");
  EXPECT_EQ(makeReply(Kind::kError, 0.0, LegVariables(), 0, std::string(256, 't')).tag,
            std::string(256, 't'));
}

// A parser error shows the offending word cut at 64 bytes with its length (a 60000-byte name in
// `get (...)`, within the 64 KiB of a text).
TEST_P(HostileInputTest, AHugeNameInATextIsEchoedCut) {
  const ExecuteResult r = exec("get (" + std::string(60000, 'X') + ")");
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.message, "1:6: unknown variable: got '" + std::string(64, 'X') +
                           "... (60000 bytes)', expected a variable (XX, YY, DD, SS, XXO, YYO, "
                           "DDO, SSO, VR, VL)");
  // A motion command with thousands of conditions: its ACCEPTED detail is cut at 1024 bytes.
  std::string text = "gostraight in 0.1";
  for (int i = 0; i < 2000; ++i) text += " until STR";
  const ExecuteResult many = exec(text);
  ASSERT_TRUE(many.success) << many.message;
  ASSERT_EQ(count(Kind::kAccepted), 1);
  for (const Reply& reply : replies_) {
    if (reply.kind == Kind::kAccepted) {
      EXPECT_LE(reply.detail.size(), kMaxReplyDetailBytes + kMaxShownMarkerBytes);
      EXPECT_NE(reply.detail.find("... ("), std::string::npos) << reply.detail.substr(0, 80);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(FreshAndAYear, HostileInputTest,
                         ::testing::Values(EngineStart{}, kYearStart),
                         [](const ::testing::TestParamInfo<EngineStart>& info) {
                           return info.param.time == 0.0 ? "fresh" : "year";
                         });

}  // namespace
}  // namespace core
}  // namespace yamabico_leg
