// Unit tests of the period planner: one period [0, 1 s] from rest with `set (SSI, 0.05)` and
// `gostraight in 0.5 until SSO = 0.1; gostraight in 0`. By hand (acceleration 0.5 m/s^2, wheel
// radius 0.05 m): the start transient gives SS = 0.25 t^2, so SSI signals at SS = 0.05
// (t = sqrt(0.2)) and SS = 0.1 (t = sqrt(0.4)), where SSO = 0.1 also ends the first command
// (the signal first); the second brakes from 0.5 sqrt(0.4) = sqrt(0.1) m/s and is still braking
// at 1 s: sqrt(0.1) - 0.5 (1 - sqrt(0.4)) m/s. Braking, SS = 0.1 + sqrt(0.1) u - 0.25 u^2 reaches
// the next threshold 0.15 at u = 2 (sqrt(0.1) - sqrt(0.05)).
#include "yamabico_leg/core/engine/period_planner.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace yamabico_leg {
namespace core {
namespace engine {
namespace {

QueuedCommand go(uint32_t id, double speed, std::vector<TerminatingCondition> until = {}) {
  QueuedCommand q;
  q.id = id;
  q.command.speed = speed;
  q.command.until = std::move(until);
  return q;
}

TerminatingCondition sso(double k) {
  TerminatingCondition c;
  c.variable = Variable::kSSO;
  c.value = k;
  return c;
}

class PeriodPlannerTest : public ::testing::Test {
 protected:
  PeriodPlannerTest() : units_(LegParameters{}) {
    units_.measured.started = true;
    units_.signals.set(Interval::kSSI, 0.05, PathState{});
    units_.fifo.push(go(1, 0.5, {sso(0.1)}));
    units_.fifo.push(go(2, 0.0));
    units_.next_id = 3;
  }
  EngineUnits units_;
};

TEST_F(PeriodPlannerTest, EventsAtTheirInstantsInOrder) {
  PeriodPlanner(units_).plan(1.0);
  EXPECT_EQ(units_.status.command_id, 1u);  // the tick instant's status, after the start
  EXPECT_TRUE(units_.log.hasPending());
  units_.log.release(1.0);
  const std::vector<Reply> out = units_.log.takeReplies();
  const double t1 = std::sqrt(0.2), t2 = std::sqrt(0.4);
  const double t3 = t2 + 2.0 * (std::sqrt(0.1) - std::sqrt(0.05));
  ASSERT_EQ(out.size(), 6u);
  EXPECT_EQ(out[0].kind, Reply::Kind::kStarted);
  EXPECT_EQ(out[0].command_id, 1u);
  EXPECT_EQ(out[0].time, 0.0);
  EXPECT_EQ(out[1].kind, Reply::Kind::kSignal);
  EXPECT_EQ(out[1].interval, Interval::kSSI);
  EXPECT_NEAR(out[1].time, t1, 1e-12);
  EXPECT_NEAR(out[1].value, 0.05, 1e-12);
  EXPECT_EQ(out[2].kind, Reply::Kind::kSignal);
  EXPECT_NEAR(out[2].time, t2, 1e-12);
  EXPECT_EQ(out[3].kind, Reply::Kind::kTerminated);
  EXPECT_EQ(out[3].command_id, 1u);
  EXPECT_EQ(out[3].detail, "SSO = 0.1");
  ASSERT_TRUE(out[3].condition);
  EXPECT_EQ(out[3].condition->variable, Variable::kSSO);
  EXPECT_EQ(out[3].condition->value, 0.1);
  EXPECT_FALSE(out[3].stop_miss);
  EXPECT_NEAR(out[3].time, t2, 1e-12);
  EXPECT_NEAR(out[3].status.sso, 0.1, 1e-12);
  EXPECT_EQ(out[4].kind, Reply::Kind::kStarted);
  EXPECT_EQ(out[4].command_id, 2u);
  EXPECT_EQ(out[4].time, out[3].time);
  EXPECT_EQ(out[5].kind, Reply::Kind::kSignal);
  EXPECT_EQ(out[5].command_id, 2u);
  EXPECT_NEAR(out[5].time, t3, 1e-12);
  EXPECT_NEAR(out[5].value, 0.15, 1e-12);
  EXPECT_EQ(units_.motion.id(), 2u);
  EXPECT_NEAR(units_.profiler.right(), 0.5 * t2 - 0.5 * (1.0 - t2), 1e-12);
  // Two command starts recorded as path samples.
  const std::vector<PathSample> samples = units_.log.takeSamples();
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_TRUE(samples[1].command_start);
  EXPECT_NEAR(samples[1].time, t2, 1e-12);
}

TEST_F(PeriodPlannerTest, WritesAContiguousProfileInJointUnits) {
  PeriodPlanner(units_).plan(1.0);
  const std::vector<WheelSegment>& w = units_.written;
  ASSERT_EQ(w.size(), 4u);  // split at the three signals (the second with the termination)
  double t = 0.0;
  for (const WheelSegment& s : w) {
    EXPECT_NEAR(s.start, t, 1e-15);
    t = s.end();
  }
  EXPECT_NEAR(t, 1.0, 1e-15);
  EXPECT_NEAR(w[0].right_acceleration, 0.5 / 0.05, 1e-12);  // rad/s^2
  EXPECT_NEAR(w.back().right_acceleration, -0.5 / 0.05, 1e-12);
  EXPECT_NEAR(w[2].start, std::sqrt(0.4), 1e-12);
  EXPECT_NEAR(w[2].right_acceleration, -0.5 / 0.05, 1e-12);
  EXPECT_NEAR(w.back().start, std::sqrt(0.4) + 2.0 * (std::sqrt(0.1) - std::sqrt(0.05)), 1e-12);
}

// The signals a plan made: one each, or a coalesced reply's count ("coalesced N signals").
struct SignalCount {
  double total = 0.0;
  int replies = 0;
  int coalesced_replies = 0;
};

SignalCount countSignals(const std::vector<Reply>& replies) {
  SignalCount n;
  const std::string prefix = "coalesced ";
  for (const Reply& r : replies) {
    if (r.kind != Reply::Kind::kSignal) continue;
    ++n.replies;
    if (r.detail.rfind(prefix, 0) == 0) {
      ++n.coalesced_replies;
      n.total += std::stod(r.detail.substr(prefix.size()));
    } else {
      n.total += 1.0;
    }
  }
  return n;
}

// The period [0, 1 s] of the fixture's commands, its profile and terminations checked by hand
// (the file's header): complete, whatever the signals did.
void expectTheWholePeriodPlanned(const EngineUnits& units, const std::vector<Reply>& out) {
  double end = 0.0;
  for (const WheelSegment& s : units.written) {
    EXPECT_NEAR(s.start, end, 1e-12);
    end = s.end();
  }
  EXPECT_NEAR(end, 1.0, 1e-12) << "the period's wheel profile was cut";
  const double t2 = std::sqrt(0.4);
  EXPECT_NEAR(units.profiler.right(), 0.5 * t2 - 0.5 * (1.0 - t2), 1e-12);
  EXPECT_EQ(units.motion.id(), 2u);
  int terminated = 0;
  for (const Reply& r : out) {
    if (r.kind != Reply::Kind::kTerminated) continue;
    ++terminated;
    EXPECT_EQ(r.command_id, 1u);
    EXPECT_NEAR(r.time, t2, 1e-12);
    EXPECT_NEAR(r.status.sso, 0.1, 1e-12);
  }
  EXPECT_EQ(terminated, 1);
}

// SS at 1 s: 0.1 + sqrt(0.1) u - 0.25 u^2 with u = 1 - sqrt(0.4): 0.18245553203 m. With SSI =
// 1e-7 that is 1824555 signals, past the default budget of 100000: before the safety net the
// plan stopped there (at SS = 0.01, t = 0.2 s), the profile and the SSO = 0.1 termination lost.
TEST_F(PeriodPlannerTest, ASignalStormIsCoalescedAndNeverCutsTheProfile) {
  units_.signals.set(Interval::kSSI, 1e-7, PathState{});
  PeriodPlanner(units_).plan(1.0);
  units_.log.release(1.0);
  const std::vector<Reply> out = units_.log.takeReplies();
  expectTheWholePeriodPlanned(units_, out);
  const SignalCount n = countSignals(out);
  EXPECT_GE(n.coalesced_replies, 1);
  EXPECT_LE(n.replies, PeriodPlanner::kMaxEventsPerPeriod + 10);
  EXPECT_NEAR(n.total, 1824555.0, 1.0);
}

// A budget of 0 injected: every signal coalesced, SSI = 1 mm: floor(182.4555) = 182 in all.
TEST_F(PeriodPlannerTest, AnExhaustedBudgetCoalescesEverySignal) {
  units_.signals.set(Interval::kSSI, 0.001, PathState{});
  PeriodPlanner(units_, 0).plan(1.0);
  units_.log.release(1.0);
  const std::vector<Reply> out = units_.log.takeReplies();
  expectTheWholePeriodPlanned(units_, out);
  const SignalCount n = countSignals(out);
  EXPECT_EQ(n.coalesced_replies, n.replies);
  EXPECT_LE(n.replies, 4);  // one a piece at most: start ramp, braking
  EXPECT_EQ(n.total, 182.0);
  EXPECT_NEAR(units_.signals[Interval::kSSI].reference, 0.182, 1e-12);
}

TEST_F(PeriodPlannerTest, FinishWithAnEmptyQueueIdles) {
  units_.fifo.pop();
  units_.fifo.pop();
  PeriodPlanner planner(units_);
  planner.finish(Reply::Kind::kTerminated, "nothing executing");
  EXPECT_FALSE(units_.log.hasPending());  // no command: no reply
  units_.fifo.push(go(5, 0.3));
  planner.plan(0.1);
  planner.finish(Reply::Kind::kTerminated, "terminate");
  EXPECT_FALSE(units_.motion.executing());
  EXPECT_EQ(units_.profiler.rightTarget(), 0.0);
  units_.log.release(1.0);
  const std::vector<Reply> out = units_.log.takeReplies();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].kind, Reply::Kind::kTerminated);
  EXPECT_NEAR(out[1].time, 0.1, 1e-15);  // at the planner's cursor, the period's end
  EXPECT_FALSE(out[1].condition);        // ended by no condition
}

}  // namespace
}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
