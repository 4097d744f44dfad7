// The paper's sequences (config/sequences/*.leg) run on a fresh core and on a core a year old
// (kYearStart: engine time 3.2e7 s, SS 1.6e7 m, DD 1e7 rad): the same replies in the same order,
// and every relative value of each (the instant and SS, DD since the start, the offsets, the
// wheel speeds, the position since the start in the start's heading frame) equal to the fresh
// run's to 1e-6. The fresh run is the reference: its values are checked by hand elsewhere
// (test_paper_examples); here only the offsets of a long life may not change them.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "engine_test_fixture.h"

namespace yamabico_leg {
namespace core {
namespace {

constexpr double kRelative = 1e-6;
// Each run is bounded: the longest sequence ends within 60 s.
constexpr double kLimit = 120.0;
// Below this centre and wheel speed an event's instant is ill-conditioned (a value reached at
// rest: SS(T - d) = k - a d^2 / 2), and a value rounded by half an ulp of DD = 1e7 (9.3e-10 rad)
// moves the instant by sqrt(2 * 9.3e-10 / a) = 6e-5 s: there the instant is compared to that.
// The speeds at that instant are as ill-conditioned: they differ by the acceleration times the
// instant's difference (and_stop_signals.leg: the last SSI and DDI signals lie on the `and stop`
// landings, reached within 1e-10 m of wheel travel before rest at the year's clock spacing, at
// up to 1e-5 m/s against 3e-8 m/s fresh).
constexpr double kRestSpeed = 1e-3;    // m/s
constexpr double kRestInstant = 2e-4;  // s

std::string readFile(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<std::filesystem::path> sequences() {
  std::vector<std::filesystem::path> out;
  for (const auto& entry :
       std::filesystem::directory_iterator(std::string(PACKAGE_SOURCE_DIR) + "/config/sequences")) {
    if (entry.path().extension() == ".leg") out.push_back(entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

class YearOffsetsTest : public EngineTestFixture {
 protected:
  // The replies of `text` run from `start` until idle and at rest; false if it did not end.
  bool runFrom(const EngineStart& start, const std::string& text, std::vector<Reply>* replies) {
    start_ = start;
    build();
    const ExecuteResult r = exec(text);
    if (!r.success) ADD_FAILURE() << r.message;
    const bool idle = runUntilIdle(kLimit);
    *replies = replies_;
    return idle;
  }
  void compareSequence(const std::filesystem::path& file);
  void expectExactLanding(const std::string& text, double every, double target, bool heading);
};

// Relative values of a reply of the year's run, in the fresh run's terms.
struct Relative {
  double t, ss, dd, x, y, xxo, yyo, ddo, sso, vr, vl;
};

Relative relative(const Reply& r, const EngineStart& start) {
  const LegVariables& s = r.status;
  // Position and XXO/YYO rotated into the frame of the start's heading (DD = start.dd).
  const double c = std::cos(start.dd), n = std::sin(start.dd);
  return {r.time - start.time,
          s.ss - start.ss,
          s.dd - start.dd,
          c * s.xx + n * s.yy,
          -n * s.xx + c * s.yy,
          c * s.xxo + n * s.yyo,
          -n * s.xxo + c * s.yyo,
          s.ddo,
          s.sso,
          s.vr,
          s.vl};
}

// The fresh run's and the year's replies of one sequence file, compared.
void YearOffsetsTest::compareSequence(const std::filesystem::path& file) {
  {
    SCOPED_TRACE(file.filename().string());
    const std::string text = readFile(file);
    std::vector<Reply> fresh, year;
    ASSERT_TRUE(runFrom(EngineStart{}, text, &fresh)) << "the fresh run did not end";
    ASSERT_TRUE(runFrom(kYearStart, text, &year)) << "the run at a year did not end";
    ASSERT_EQ(fresh.size(), year.size());
    for (std::size_t i = 0; i < fresh.size(); ++i) {
      const Reply& f = fresh[i];
      const Reply& y = year[i];
      SCOPED_TRACE("reply " + std::to_string(i) + " " + replyKindName(f.kind) + " of command " +
                   std::to_string(f.command_id) + " '" + f.detail + "'");
      ASSERT_EQ(f.kind, y.kind);
      EXPECT_EQ(f.command_id, y.command_id);
      EXPECT_EQ(f.detail, y.detail);
      const Relative a = relative(f, EngineStart{});
      const Relative b = relative(y, kYearStart);
      const bool at_rest = std::abs(f.status.vr) < kRestSpeed && std::abs(f.status.vl) < kRestSpeed;
      // Replies made before tick 0 (ACCEPTED, VALUE) carry no tick's instant.
      if (f.time > 0.0) {
        EXPECT_NEAR(a.t, b.t, at_rest ? kRestInstant : kRelative);
      }
      EXPECT_NEAR(a.ss, b.ss, kRelative);
      EXPECT_NEAR(a.dd, b.dd, kRelative);
      EXPECT_NEAR(a.x, b.x, kRelative);
      EXPECT_NEAR(a.y, b.y, kRelative);
      EXPECT_NEAR(a.xxo, b.xxo, kRelative);
      EXPECT_NEAR(a.yyo, b.yyo, kRelative);
      EXPECT_NEAR(a.ddo, b.ddo, kRelative);
      EXPECT_NEAR(a.sso, b.sso, kRelative);
      const double speed = at_rest ? params_.acceleration * kRestInstant : kRelative;
      EXPECT_NEAR(a.vr, b.vr, speed);
      EXPECT_NEAR(a.vl, b.vl, speed);
      if (f.kind == Reply::Kind::kSignal) {
        const double base = f.interval == Interval::kSSI ? kYearStart.ss : kYearStart.dd;
        EXPECT_NEAR(f.value, y.value - base, kRelative);
      }
    }
  }
}

// Every sequence, and_stop_signals.leg included: at DD = 1e7 rad the spacing of doubles
// (1.9e-9 rad) exceeds the 1e-9 of an `and stop` landing and of a DDI threshold, so SS and DD are
// held as a base and an offset (CoordinateBase): as absolute doubles the spin stopped 2-4e-9 rad
// short of its target and the last DDI signal, exactly at the target, came after the command.
TEST_F(YearOffsetsTest, PaperSequencesGiveTheFreshRunsRepliesAtAYear) {
  const std::vector<std::filesystem::path> files = sequences();
  ASSERT_GE(files.size(), 7u);
  for (const std::filesystem::path& file : files) compareSequence(file);
}

// A transient keeps time with the clock at a year: the wheel speeds at every tick of a 2 s ramp
// (0 -> 1 m/s at 0.5 m/s^2) equal the fresh run's to 1e-8 m/s. Planned in absolute time, each
// period was fl(t + 0.01) - t = 0.01 + 1.6e-9 s long at t = 3.2e7 and the ramp ran ahead of the
// clock by 0.5 * 1.6e-9 m/s a tick: 1.6e-7 m/s after 200 ticks.
TEST_F(YearOffsetsTest, TransientsKeepTimeWithTheClockAtAYear) {
  std::vector<double> fresh;
  for (const EngineStart& start : {EngineStart{}, kYearStart}) {
    start_ = start;
    build();
    ASSERT_TRUE(exec("gostraight in 1 until SSO = 3").success);
    for (int k = 0; k <= 250; ++k) {
      tickOnce();
      if (start.time == 0.0) {
        fresh.push_back(status().vr);
      } else {
        ASSERT_NEAR(status().vr, fresh[static_cast<std::size_t>(k)], 1e-8) << "tick " << k;
      }
    }
  }
}

// Past 1000 km the absolute conditions and updates still work: `until SS = k` a metre ahead of
// SS = 1.6e7 m ends there, and `update (SS, v)` moves SS and SSO's reference together.
TEST_F(YearOffsetsTest, AbsoluteTargetsAndUpdatesPast1000Km) {
  start_ = kYearStart;
  build();
  ASSERT_TRUE(exec("gostraight in 0.4 until SS = 16000001 and stop").success);
  ASSERT_TRUE(runUntilIdle(kLimit));
  const Reply done = one(Kind::kTerminated, 1);
  // One spacing of doubles at 1.6e7 m is 1.9e-9 m (doc/semantics.md "Value ranges").
  EXPECT_NEAR(done.status.ss, 16000001.0, 2e-9);
  EXPECT_NEAR(done.status.sso, 1.0, 1e-8);
  ASSERT_TRUE(exec("update (SS, 16500000)").success);
  EXPECT_EQ(status().ss, 16500000.0);
  EXPECT_NEAR(status().sso, 1.0, 1e-8);
  ASSERT_TRUE(exec("gostraight in 0.4 until SSO = 0.5").success);
  ASSERT_TRUE(runUntilIdle(kLimit) || !all(Kind::kTerminated, 2).empty());
  EXPECT_NEAR(one(Kind::kTerminated, 2).status.ss, 16500000.5, 1e-8);
}

// The brain wraps DD (`update (DD, DD mod 2 pi)`) while a spin runs `until DDO = 90 deg`: DDO
// goes on from where it was, the spin ends a quarter turn after its start, and the heading keeps
// its direction (XX, YY unchanged by the update).
TEST_F(YearOffsetsTest, WrappingDdKeepsDdoContinuous) {
  start_ = kYearStart;
  build();
  // 0.28 rad/s: a quarter turn takes about 6 s, half way at 2 s.
  ASSERT_TRUE(exec("spin in 0.05 until DDO = 90 deg").success);
  tickTo(2.0);
  const double dd = status().dd;
  const double ddo = status().ddo;
  ASSERT_TRUE(all(Kind::kTerminated, 1).empty());
  ASSERT_GT(ddo, 0.1);
  const double wrapped = std::fmod(dd, 2.0 * M_PI);
  std::ostringstream update;
  update.precision(17);
  update << "update (DD, " << wrapped << ")";
  ASSERT_TRUE(exec(update.str()).success);
  EXPECT_EQ(status().dd, wrapped);
  EXPECT_NEAR(status().ddo, ddo, 1e-8);  // DD - d0 with d0 shifted alike
  tickOnce();
  EXPECT_GT(status().ddo, ddo);
  EXPECT_LT(status().dd, 2.0 * M_PI + M_PI) << "the wrap was lost at the next tick";
  ASSERT_TRUE(runUntilIdle(kLimit) || !all(Kind::kTerminated, 1).empty());
  const Reply done = one(Kind::kTerminated, 1);
  EXPECT_NEAR(done.status.ddo, M_PI / 2.0, 1e-9);
  // The rest of the quarter turn from the wrapped heading.
  EXPECT_NEAR(done.status.dd, wrapped + (M_PI / 2.0 - ddo), 1e-9);
}

// Command 1 of `text` from rest: its TERMINATED offset (SSO or DDO, `heading`) and absolute
// value (SS or DD, from 0) at `target` to 1e-9, every SIGNAL at the next multiple of `every`.
void YearOffsetsTest::expectExactLanding(const std::string& text, double every, double target,
                                         bool heading) {
  SCOPED_TRACE(text);
  ASSERT_TRUE(exec(text).success);
  ASSERT_TRUE(runUntilIdle(200.0));
  const LegVariables done = one(Kind::kTerminated, 1).status;
  EXPECT_NEAR(heading ? done.ddo : done.sso, target, 1e-9);
  EXPECT_NEAR(heading ? done.dd : done.ss, target, 1e-9);
  const std::vector<Reply> signals = all(Kind::kSignal);
  const double expected = std::floor(target / every + 1e-9);
  ASSERT_GE(static_cast<double>(signals.size()), expected - 1.0);
  ASSERT_LE(static_cast<double>(signals.size()), expected);
  for (std::size_t i = 0; i < signals.size(); ++i) {
    EXPECT_NEAR(signals[i].value, every * static_cast<double>(i + 1), 1e-9) << "signal " << i;
  }
}

// The offsets are moved into the base once past CoordinateBase::kRebaseAt (64 m or rad), in the
// middle of a motion here: 100 m at 1 m/s with a signal every 10 m, stopped on SSO = 100. The
// landing and every threshold hold as exactly as in a short run (by hand: from SS = 0, a
// threshold every 10 m; the last one on the landing may or may not be reached).
TEST_F(YearOffsetsTest, OffsetsMovedIntoTheBaseMidMotionStayExact) {
  expectExactLanding("set (SSI, 10); gostraight in 1 until SSO = 100 and stop", 10.0, 100.0, false);
  // An absolute target past the base: SS = 130.25, 30.25 m on.
  ASSERT_TRUE(exec("gostraight in 1 until SS = 130.25 and stop").success);
  ASSERT_TRUE(runUntilIdle(400.0));
  EXPECT_NEAR(one(Kind::kTerminated, 2).status.ss, 130.25, 1e-9);
}

// The same for DD: a spin of 80 rad (right wheel 0.36 m/s, tread 0.36 m: 2 rad/s), a signal every
// radian, stopped on DDO = 80 rad; then an absolute DD target behind it.
TEST_F(YearOffsetsTest, HeadingTurnsMovedIntoTheBaseMidSpinStayExact) {
  expectExactLanding("set (DDI, 1); spin in 0.36 until DDO = 80 and stop", 1.0, 80.0, true);
  ASSERT_TRUE(exec("reset (DDI); spin in -0.36 until DD = 70.5 and stop").success);
  ASSERT_TRUE(runUntilIdle(400.0));
  EXPECT_NEAR(one(Kind::kTerminated, 2).status.dd, 70.5, 1e-9);
  // The pose's heading modulo 2 pi: 70.5 - 22 pi.
  EXPECT_NEAR(std::remainder(status().dd, 2.0 * M_PI), 70.5 - 22.0 * M_PI, 1e-9);
}

}  // namespace
}  // namespace core
}  // namespace yamabico_leg
