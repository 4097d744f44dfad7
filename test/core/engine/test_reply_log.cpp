// Unit tests of the reply log: replies of the present go out at once, planned ones wait for
// their instant, the executing command as the released replies tell it, and the abort rollback.
#include "yamabico_leg/core/engine/reply_log.h"

#include <gtest/gtest.h>

namespace yamabico_leg {
namespace core {
namespace engine {
namespace {

Reply at(Reply::Kind kind, double time, uint32_t id, const std::string& tag = "") {
  return makeReply(kind, time, LegVariables{}, id, tag);
}

TEST(ReplyLogTest, PostedRepliesAreOutAtOnce) {
  ReplyLog log;
  log.post(at(Reply::Kind::kAccepted, 0.0, 1));
  const std::vector<Reply> out = log.takeReplies();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, Reply::Kind::kAccepted);
  EXPECT_TRUE(log.takeReplies().empty());
}

TEST(ReplyLogTest, PlannedRepliesWaitForTheirInstantInOrder) {
  ReplyLog log;
  log.plan(at(Reply::Kind::kStarted, 0.10, 1, "a"));
  log.plan(at(Reply::Kind::kTerminated, 0.25, 1, "a"));
  log.plan(at(Reply::Kind::kStarted, 0.25, 2, "b"));
  log.release(0.2);
  EXPECT_TRUE(log.hasPending());
  EXPECT_EQ(log.announcedId(), 1u);
  EXPECT_EQ(log.announcedTag(), "a");
  std::vector<Reply> out = log.takeReplies();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].time, 0.10);
  log.release(0.25);
  EXPECT_FALSE(log.hasPending());
  out = log.takeReplies();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].kind, Reply::Kind::kTerminated);
  EXPECT_EQ(out[1].command_id, 2u);
  EXPECT_EQ(out[1].tag, "b");  // moved, not emptied
  EXPECT_EQ(log.announcedId(), 2u);
}

TEST(ReplyLogTest, SamplesOfCommandStartsComeOutWithTheirReply) {
  ReplyLog log;
  PathSample sample;
  sample.time = 0.3;
  sample.command_start = true;
  log.plan(at(Reply::Kind::kStarted, 0.3, 1), sample);
  log.record(PathSample{});
  log.release(0.3);
  const std::vector<PathSample> samples = log.takeSamples();
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_TRUE(samples[1].command_start);
  EXPECT_EQ(samples[1].time, 0.3);
}

TEST(ReplyLogTest, QuietDropsReleasedRepliesButKeepsSamples) {
  ReplyLog log;
  log.setQuiet(true);
  PathSample sample;
  log.plan(at(Reply::Kind::kStarted, 0.1, 1), sample);
  log.release(1.0);
  EXPECT_TRUE(log.takeReplies().empty());
  EXPECT_EQ(log.takeSamples().size(), 1u);
  EXPECT_EQ(log.announcedId(), 1u);
}

TEST(ReplyLogTest, DropPendingNamesTheCommandsThatNeverStarted) {
  ReplyLog log;
  log.plan(at(Reply::Kind::kStarted, 0.0, 1, "a"));
  log.release(0.0);
  log.plan(at(Reply::Kind::kTerminated, 0.5, 1, "a"));
  log.plan(at(Reply::Kind::kStarted, 0.5, 2, "b"));
  log.plan(at(Reply::Kind::kStarted, 0.7, 3, "c"));
  const auto never = log.dropPending();
  ASSERT_EQ(never.size(), 2u);
  EXPECT_EQ(never[0].first, 2u);
  EXPECT_EQ(never[0].second, "b");
  EXPECT_EQ(never[1].first, 3u);
  EXPECT_FALSE(log.hasPending());
  EXPECT_EQ(log.announcedId(), 1u);  // still executing as far as the brain knows
}

TEST(ReplyLogTest, ShiftPendingReachesEveryPlannedReply) {
  ReplyLog log;
  log.plan(at(Reply::Kind::kSignal, 0.5, 1));
  log.plan(at(Reply::Kind::kTerminated, 0.6, 1));
  log.shiftPending([](Reply& r) { r.status.xx += 2.0; });
  log.release(1.0);
  for (const Reply& r : log.takeReplies()) EXPECT_EQ(r.status.xx, 2.0);
}

TEST(ReplyTest, FactoryAndFinalKinds) {
  LegVariables status;
  status.ss = 1.5;
  const Reply r = makeReply(Reply::Kind::kTerminated, 2.0, status, 7, "tag", "SSO = 1");
  EXPECT_EQ(r.kind, Reply::Kind::kTerminated);
  EXPECT_EQ(r.time, 2.0);
  EXPECT_EQ(r.command_id, 7u);
  EXPECT_EQ(r.tag, "tag");
  EXPECT_EQ(r.detail, "SSO = 1");
  EXPECT_EQ(r.status.ss, 1.5);
  const Reply s = makeSignalReply(Interval::kDDI, 0.5, 3, "", 1.0, status);
  EXPECT_EQ(s.variable, "DDI");
  EXPECT_EQ(s.interval, Interval::kDDI);
  const Reply v = makeValueReply(Variable::kXXO, 0.25, "get", 1.0, status);
  EXPECT_EQ(v.variable, "XXO");
  EXPECT_FALSE(v.interval);
  EXPECT_TRUE(isFinal(Reply::Kind::kTerminated));
  EXPECT_TRUE(isFinal(Reply::Kind::kCancelled));
  EXPECT_TRUE(isFinal(Reply::Kind::kAborted));
  EXPECT_FALSE(isFinal(Reply::Kind::kAccepted));
  EXPECT_FALSE(isFinal(Reply::Kind::kStarted));
  EXPECT_FALSE(isFinal(Reply::Kind::kSignal));
  EXPECT_FALSE(isFinal(Reply::Kind::kValue));
  EXPECT_FALSE(isFinal(Reply::Kind::kError));
}

}  // namespace
}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
