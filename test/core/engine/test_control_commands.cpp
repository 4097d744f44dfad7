// Unit tests of the control commands (paper 2.2.2): get, update as one coordinate shift (the
// value written, the latch, the interval reference and the planned replies moved by the same
// delta), and the deferred set / reset / terminate / cancel in order at the tick.
#include "yamabico_leg/core/engine/control_commands.h"

#include <gtest/gtest.h>

#include "yamabico_leg/core/engine/engine_units.h"

namespace yamabico_leg {
namespace core {
namespace engine {
namespace {

QueuedCommand queued(uint32_t id) {
  QueuedCommand q;
  q.id = id;
  q.command.speed = 0.2;
  q.command.tag = "t" + std::to_string(id);
  return q;
}

ControlCommand control(ControlCommand::Kind kind, Interval interval = Interval::kSSI,
                       double value = 0.0) {
  ControlCommand c;
  c.kind = kind;
  c.interval = interval;
  c.value = value;
  return c;
}

class ControlCommandsTest : public ::testing::Test {
 protected:
  ControlCommandsTest() : units_(LegParameters{}) {
    units_.measured.started = true;
    units_.measured.time = 2.0;
    units_.measured.pose = PathState{1.0, 2.0, 0.5, 3.0};
    units_.status = units_.measuredStatus();
  }
  EngineUnits units_;
};

TEST_F(ControlCommandsTest, CoordinateTable) {
  EXPECT_EQ(coordinateOf(Variable::kXX)->pose, &PathState::x);
  EXPECT_EQ(coordinateOf(Variable::kDD)->signal, Interval::kDDI);
  EXPECT_EQ(coordinateOf(Variable::kSS)->reference, &Latch::s0);
  EXPECT_FALSE(coordinateOf(Variable::kYY)->signal);
  EXPECT_EQ(coordinateOf(Variable::kXXO), nullptr);
  EXPECT_EQ(coordinateOf(Variable::kVR), nullptr);
}

TEST_F(ControlCommandsTest, GetRepliesTheValueNow) {
  EXPECT_EQ(ControlCommands::get(units_, Variable::kDD), 0.5);
  const std::vector<Reply> out = units_.log.takeReplies();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].kind, Reply::Kind::kValue);
  EXPECT_EQ(out[0].variable, "DD");
  EXPECT_EQ(out[0].detail, "get");
  EXPECT_EQ(out[0].time, 2.0);
}

TEST_F(ControlCommandsTest, UpdateShiftsTheCoordinateAndKeepsTheOffset) {
  units_.signals.set(Interval::kSSI, 0.1, units_.measured.pose);  // reference 3
  units_.log.plan(makeSignalReply(Interval::kSSI, 3.1, 0, "", 2.005, units_.status));
  units_.log.plan(makeSignalReply(Interval::kDDI, 0.6, 0, "", 2.006, units_.status));
  const double sso = units_.status.sso;
  ControlCommands::update(units_, Variable::kSS, 10.0);  // delta 7
  // The base takes the whole metres: the path state holds offsets from SS = 10.
  const CoordinateBase& base = units_.base;
  EXPECT_EQ(base.ssBase(), 10.0);
  EXPECT_EQ(units_.measured.pose.s, 0.0);
  EXPECT_EQ(units_.status.ss, 10.0);
  EXPECT_EQ(units_.status.sso, sso);
  EXPECT_EQ(base.ss(units_.motion.latch().s0), 7.0);
  EXPECT_EQ(base.ss(units_.signals[Interval::kSSI].reference), 10.0);
  std::vector<Reply> out = units_.log.takeReplies();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].variable, "SS");
  EXPECT_EQ(out[0].value, 10.0);
  EXPECT_EQ(out[0].detail, "update");
  units_.log.release(3.0);
  out = units_.log.takeReplies();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_DOUBLE_EQ(out[0].value, 10.1);  // the SSI signal moved with SS
  EXPECT_EQ(out[0].status.ss, 10.0);
  EXPECT_DOUBLE_EQ(out[1].value, 0.6);  // the DDI signal did not
  EXPECT_EQ(out[1].status.ss, 10.0);
}

TEST_F(ControlCommandsTest, UpdateOfXXMovesNoSignal) {
  units_.signals.set(Interval::kSSI, 0.1, units_.measured.pose);
  ControlCommands::update(units_, Variable::kXX, -1.0);
  EXPECT_EQ(units_.measured.pose.x, -1.0);
  EXPECT_EQ(units_.motion.latch().x0, -2.0);
  EXPECT_EQ(units_.signals[Interval::kSSI].reference, 3.0);
}

TEST_F(ControlCommandsTest, DeferredSetAndResetInOrder) {
  units_.controls.defer(control(ControlCommand::Kind::kSet, Interval::kDDI, 0.25), 1);
  units_.controls.defer(control(ControlCommand::Kind::kReset, Interval::kSSI), 1);
  EXPECT_FALSE(units_.controls.empty());
  ControlCommands::applyDeferred(units_);
  EXPECT_TRUE(units_.controls.empty());
  EXPECT_TRUE(units_.signals[Interval::kDDI].active);
  EXPECT_EQ(units_.signals[Interval::kDDI].interval, 0.25);
  EXPECT_EQ(units_.signals[Interval::kDDI].reference, 0.5);
  const std::vector<Reply> out = units_.log.takeReplies();
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].variable, "DDI");
  EXPECT_EQ(out[0].interval, Interval::kDDI);
  EXPECT_EQ(out[0].detail, "set");
  EXPECT_EQ(out[0].value, 0.25);
  EXPECT_EQ(out[1].detail, "reset");
  EXPECT_EQ(out[1].value, 0.0);
}

TEST_F(ControlCommandsTest, CancelRemovesOnlyTheCommandsAcceptedBeforeIt) {
  units_.fifo.push(queued(1));
  units_.fifo.push(queued(2));
  units_.fifo.push(queued(3));
  units_.controls.defer(control(ControlCommand::Kind::kCancel), 3);
  ControlCommands::applyDeferred(units_);
  const std::vector<Reply> out = units_.log.takeReplies();
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].kind, Reply::Kind::kAccepted);
  EXPECT_EQ(out[0].detail, "cancel");
  EXPECT_EQ(out[1].kind, Reply::Kind::kCancelled);
  EXPECT_EQ(out[1].command_id, 1u);
  EXPECT_EQ(out[2].command_id, 2u);
  EXPECT_EQ(out[2].tag, "t2");
  ASSERT_EQ(units_.fifo.waiting(), 1u);
  EXPECT_EQ(units_.fifo.commands().front().id, 3u);
}

TEST_F(ControlCommandsTest, TerminateIdleOnlyAcknowledges) {
  units_.controls.defer(control(ControlCommand::Kind::kTerminate), 1);
  ControlCommands::applyDeferred(units_);
  const std::vector<Reply> out = units_.log.takeReplies();
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].detail, "terminate: no motion command executing");
}

TEST_F(ControlCommandsTest, TerminateEndsTheExecutingCommandAndStartsTheNext) {
  units_.motion.start(queued(1), units_.measured.pose, units_.base, &units_.profiler,
                      units_.parameters, false);
  units_.fifo.push(queued(2));
  units_.controls.defer(control(ControlCommand::Kind::kTerminate), 3);
  ControlCommands::applyDeferred(units_);
  const std::vector<Reply> out = units_.log.takeReplies();
  ASSERT_EQ(out.size(), 3u);
  EXPECT_EQ(out[0].kind, Reply::Kind::kAccepted);
  EXPECT_EQ(out[0].detail, "terminate");
  EXPECT_EQ(out[1].kind, Reply::Kind::kTerminated);
  EXPECT_EQ(out[1].command_id, 1u);
  EXPECT_EQ(out[1].detail, "terminate");
  EXPECT_EQ(out[1].time, 2.0);
  EXPECT_EQ(out[2].kind, Reply::Kind::kStarted);
  EXPECT_EQ(out[2].command_id, 2u);
  EXPECT_EQ(units_.motion.id(), 2u);
  EXPECT_EQ(units_.log.announcedId(), 2u);
}

}  // namespace
}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
