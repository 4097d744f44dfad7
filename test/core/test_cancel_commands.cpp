// LegEngine::cancelCommands (leg/sequence's cancel, doc/contract.md 7.4) and
// LegEngine::execute(std::vector<MotionCommand>) (a goal's structured commands, all or nothing).
// Ideal kinematic simulator, default parameters: acceleration a = 0.5 m/s^2, synchronized
// transients, 100 Hz. Expected values by hand: a ramp 0 -> v covers v^2 / (2 a) in v / a seconds,
// a change v0 -> v1 covers (v0 + v1) / 2 * |v1 - v0| / a.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "engine_test_fixture.h"

namespace yamabico_leg {
namespace core {
namespace {

constexpr double kExact = 1e-9;

class CancelCommandsTest : public EngineTestFixture {
 protected:
  void SetUp() override { build(); }
};

TEST_F(CancelCommandsTest, MiddleWaitingCommandCancelledNeighboursRunOn) {
  const ExecuteResult r = exec(
      "gostraight in 0.3 until SSO = 1\n"
      "spin in 0.5 until DDO = 1\n"
      "gostraight in 0.2 until SSO = 0.1");
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(r.ids, (std::vector<uint32_t>{1, 2, 3}));
  tickTo(0.5);
  engine_->cancelCommands({2}, "preempted");
  EXPECT_TRUE(all(Kind::kCancelled, 2).empty());  // deferred to the next tick, like cancel
  const double t_cancel = nextTickTime();         // 0.51 s
  ASSERT_TRUE(runUntilIdle(30.0));
  const Reply cancelled = one(Kind::kCancelled, 2);
  EXPECT_NEAR(cancelled.time, t_cancel, kExact);
  EXPECT_EQ(cancelled.detail, "preempted");
  EXPECT_TRUE(all(Kind::kStarted, 2).empty());
  // Command 1 to its own end: ramp 0.6 s covers 0.09 m, the other 0.91 m at 0.3 m/s.
  const double t1 = 0.6 + 0.91 / 0.3;
  EXPECT_NEAR(one(Kind::kTerminated, 1).time, t1, kExact);
  // Command 3 starts there: 0.3 -> 0.2 in 0.2 s covers 0.05 m, the other 0.05 m at 0.2 m/s
  // take 0.25 s.
  EXPECT_NEAR(one(Kind::kStarted, 3).time, t1, kExact);
  const Reply end3 = one(Kind::kTerminated, 3);
  EXPECT_NEAR(end3.time, t1 + 0.45, kExact);
  EXPECT_NEAR(end3.status.sso, 0.1, kExact);
  EXPECT_NEAR(end3.status.ss, 1.1, kExact);
  EXPECT_NEAR(end3.status.dd, 0.0, kExact);  // the spin never ran
  for (uint32_t id : {1u, 2u, 3u}) EXPECT_EQ(finals(id), 1u) << id;
}

TEST_F(CancelCommandsTest, ExecutingAndItsWaitingOnesEndOtherClientsCommandStarts) {
  // "Goal" A: 1 and 2; another client: 3.
  ASSERT_TRUE(exec("gostraight in 0.3\ngostraight in 0.5 until SSO = 0.2").success);
  ASSERT_TRUE(exec("gostraight in 0.2 until SSO = 0.1").success);
  tickTo(1.0);
  engine_->cancelCommands({1, 2}, "preempted");
  const double t = nextTickTime();  // 1.01 s
  ASSERT_TRUE(runUntilIdle(30.0));
  const Reply end1 = one(Kind::kTerminated, 1);
  EXPECT_EQ(end1.detail, "preempted");
  EXPECT_NEAR(end1.time, t, kExact);
  // SS at 1.01 s: 0.09 + 0.3 * (1.01 - 0.6) = 0.213.
  EXPECT_NEAR(end1.status.ss, 0.213, kExact);
  const Reply cancelled2 = one(Kind::kCancelled, 2);
  EXPECT_EQ(cancelled2.detail, "preempted");
  EXPECT_NEAR(cancelled2.time, t, kExact);
  EXPECT_TRUE(all(Kind::kStarted, 2).empty());
  // The order at that instant (LegEngine::cancelCommands): CANCELLED, TERMINATED, STARTED.
  EXPECT_LT(indexOf(Kind::kCancelled, 2), indexOf(Kind::kTerminated, 1));
  EXPECT_LT(indexOf(Kind::kTerminated, 1), indexOf(Kind::kStarted, 3));
  // Command 3 starts at once from 0.3 m/s (the paper's transient, as after terminate):
  // 0.3 -> 0.2 in 0.2 s covers 0.05 m, then 0.05 m at 0.2 m/s in 0.25 s.
  const Reply start3 = one(Kind::kStarted, 3);
  EXPECT_NEAR(start3.time, t, kExact);
  EXPECT_NEAR(start3.status.vr, 0.3, kExact);
  const Reply end3 = one(Kind::kTerminated, 3);
  EXPECT_NEAR(end3.time, t + 0.45, kExact);
  EXPECT_NEAR(end3.status.sso, 0.1, kExact);
  EXPECT_NEAR(end3.status.ss, 0.313, kExact);
  for (uint32_t id : {1u, 2u, 3u}) EXPECT_EQ(finals(id), 1u) << id;
}

TEST_F(CancelCommandsTest, UnknownAndFinishedIdsAreIgnoredWithoutReply) {
  // Command 1: the 0.6 s ramp covers 0.09 m, the last 0.01 m at 0.3 m/s: ends at 0.6333 s.
  ASSERT_TRUE(exec("gostraight in 0.3 until SSO = 0.1\ngostraight in 0.3").success);
  tickTo(1.0);
  ASSERT_EQ(finals(1), 1u);
  const std::size_t before = replies_.size();
  engine_->cancelCommands({1, 99}, "preempted");  // finished, unknown
  engine_->cancelCommands({}, "preempted");
  tickOnce();
  tickOnce();
  EXPECT_EQ(replies_.size(), before);  // no reply at all
  EXPECT_EQ(engine_->status().command_id, 2u);
  EXPECT_EQ(finals(2), 0u);
  EXPECT_NEAR(engine_->status().vr, 0.3, kExact);
  // A second cancel of the same id after it ended is harmless too.
  engine_->cancelCommands({2}, "preempted");
  engine_->cancelCommands({2}, "preempted");
  tickOnce();
  EXPECT_EQ(finals(2), 1u);
  EXPECT_EQ(one(Kind::kTerminated, 2).detail, "preempted");
  tickOnce();
  EXPECT_EQ(finals(2), 1u);
}

MotionCommand straight(double speed, double sso, const std::string& tag) {
  MotionCommand c;
  c.speed = speed;
  TerminatingCondition until;
  until.variable = Variable::kSSO;
  until.value = sso;
  c.until.push_back(until);
  c.tag = tag;
  return c;
}

TEST_F(CancelCommandsTest, StructuredCommandsAllOrNothing) {
  MotionCommand bad = straight(0.3, 1.0, "b");
  bad.operation = Operation::kTurn;
  bad.radius = 0.0;  // turn with 0: an error
  const ExecuteResult rejected = engine_->execute({straight(0.3, 1.0, "a"), bad});
  collect();
  EXPECT_FALSE(rejected.success);
  EXPECT_EQ(rejected.message.rfind("commands[1]: ", 0), 0u) << rejected.message;
  EXPECT_TRUE(rejected.ids.empty());
  ASSERT_EQ(replies_.size(), 1u);  // one ERROR, nothing ACCEPTED
  EXPECT_EQ(replies_[0].kind, Kind::kError);

  const ExecuteResult ok = engine_->execute({straight(0.3, 0.5, "a"), straight(0.2, 0.1, "b")});
  collect();
  ASSERT_TRUE(ok.success) << ok.message;
  EXPECT_EQ(ok.ids, (std::vector<uint32_t>{1, 2}));
  EXPECT_EQ(one(Kind::kAccepted, 2).tag, "b");
}

TEST_F(CancelCommandsTest, StructuredCommandsThatOverflowTheFifoAreRejectedWhole) {
  params_.fifo_capacity = 2;
  build();
  const ExecuteResult r =
      engine_->execute({straight(0.3, 0.5, "a"), straight(0.3, 0.5, "b"), straight(0.3, 0.5, "c")});
  collect();
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("FIFO is full"), std::string::npos) << r.message;
  EXPECT_TRUE(all(Kind::kAccepted, 1).empty());
}

}  // namespace
}  // namespace core
}  // namespace yamabico_leg
