#include "yamabico_leg/core/engine/control_commands.h"

#include "yamabico_leg/core/engine/engine_units.h"
#include "yamabico_leg/core/engine/period_planner.h"

namespace yamabico_leg {
namespace core {
namespace engine {
namespace {

constexpr Coordinate kCoordinates[] = {
    {Variable::kXX, &PathState::x, &Latch::x0, &LegVariables::xx, std::nullopt},
    {Variable::kYY, &PathState::y, &Latch::y0, &LegVariables::yy, std::nullopt},
    {Variable::kDD, &PathState::theta, &Latch::d0, &LegVariables::dd, Interval::kDDI},
    {Variable::kSS, &PathState::s, &Latch::s0, &LegVariables::ss, Interval::kSSI},
};

}  // namespace

const Coordinate* coordinateOf(Variable variable) {
  for (const Coordinate& c : kCoordinates) {
    if (c.variable == variable) return &c;
  }
  return nullptr;
}

double ControlCommands::get(EngineUnits& units, Variable variable) {
  const double value = units.status.value(variable);
  units.log.post(makeValueReply(variable, value, "get", units.measured.time, units.status));
  return value;
}

namespace {

// The offsets along coordinate `c` in the units (pose, latch, signal references, the journal's
// records) move by `delta`: a coordinate shift.
void shiftOffsets(EngineUnits& units, const Coordinate& c, double delta) {
  units.measured.pose.*c.pose += delta;
  units.motion.shiftLatch(c.reference, delta);
  if (c.signal) units.signals.shift(*c.signal, delta);
  for (PlanRecord& r : units.journal) {
    r.pose.*c.pose += delta;
    r.motion.shiftLatch(c.reference, delta);
  }
}

}  // namespace

void ControlCommands::update(EngineUnits& units, Variable variable, double value, bool reply) {
  const Coordinate* c = coordinateOf(variable);
  if (c == nullptr) return;  // validateControlCommand admits only XX YY DD SS
  const double delta = value - units.status.*c->status;
  PathState& pose = units.measured.pose;
  const Pose2 before = worldPoseOf(pose, units.base);
  // The value itself is written (not old + delta, which rounds): SS and DD as a new base and
  // the value's offset from it.
  const double offset = variable == Variable::kSS   ? units.base.setSs(value)
                        : variable == Variable::kDD ? units.base.setDd(value)
                                                    : value;
  shiftOffsets(units, *c, offset - pose.*c->pose);
  pose.*c->pose = offset;
  // Set to a value the caller knows: its uncertainty is the caller's, taken as none.
  if (variable == Variable::kXX) units.odometry_step.setExact(0);
  if (variable == Variable::kYY) units.odometry_step.setExact(1);
  if (variable == Variable::kDD) units.odometry_step.setExact(2);
  // XX YY DD move the world frame's correction; SS moves no frame.
  if (variable != Variable::kSS) units.world.moved(before, worldPoseOf(pose, units.base));
  units.status.*c->status = value;
  units.log.shiftPending([&](Reply& planned) {
    planned.status.*c->status += delta;
    if (planned.kind == Reply::Kind::kSignal && c->signal && planned.interval == c->signal) {
      planned.value += delta;
    }
  });
  if (reply) {
    units.log.post(makeValueReply(variable, value, "update", units.measured.time, units.status));
  }
}

void ControlCommands::rebase(EngineUnits& units) {
  const PathState& pose = units.measured.pose;
  if (const double shift = units.base.rebaseSs(pose.s)) {
    shiftOffsets(units, *coordinateOf(Variable::kSS), shift);
  }
  if (const double shift = units.base.rebaseDd(pose.theta)) {
    shiftOffsets(units, *coordinateOf(Variable::kDD), shift);
  }
}

void ControlCommands::followWorld(EngineUnits& units, const Pose2& world_from_odom) {
  const Pose2 world = composePose(
      world_from_odom, units.world.odomPose(worldPoseOf(units.measured.pose, units.base)));
  update(units, Variable::kXX, world.x, false);
  update(units, Variable::kYY, world.y, false);
  update(units, Variable::kDD, world.theta, false);
  units.world.set(world_from_odom);  // the localizer's value itself (the updates round)
}

void ControlCommands::applyDeferred(EngineUnits& units) {
  std::vector<Deferred> deferred;
  deferred.swap(units.controls.deferred_);
  const double now = units.measured.time;
  for (const Deferred& d : deferred) {
    // Each reply carries the status of its instant, after what the previous commands did.
    units.status = units.measuredStatus();
    const LegVariables& status = units.status;
    if (d.by_ids) {
      cancelIds(units, d.ids, d.detail);
      continue;
    }
    const ControlCommand& c = d.command;
    switch (c.kind) {
      case ControlCommand::Kind::kSet:
        units.signals.set(c.interval, c.value, units.measured.pose);
        units.log.post(makeValueReply(c.interval, c.value, "set", now, status));
        break;
      case ControlCommand::Kind::kReset:
        units.signals.reset(c.interval);
        units.log.post(makeValueReply(c.interval, 0.0, "reset", now, status));
        break;
      case ControlCommand::Kind::kTerminate: {
        const bool executing = units.motion.executing();
        units.log.post(
            makeReply(Reply::Kind::kAccepted, now, status, 0, {},
                      executing ? "terminate" : "terminate: no motion command executing"));
        if (executing) {
          PeriodPlanner(units).finish(Reply::Kind::kTerminated, "terminate");
          units.log.release(now);
        }
        break;
      }
      case ControlCommand::Kind::kCancel:
        units.log.post(makeReply(Reply::Kind::kAccepted, now, status, 0, {}, "cancel"));
        for (QueuedCommand& q : units.fifo.removeBefore(d.next_id)) {
          units.log.post(
              makeReply(Reply::Kind::kCancelled, now, status, q.id, q.command.tag, "cancel"));
        }
        break;
      default:
        break;
    }
  }
}

void ControlCommands::cancelIds(EngineUnits& units, const std::set<uint32_t>& ids,
                                const std::string& detail) {
  const double now = units.measured.time;
  // The waiting ones first, so that the command started after the executing one ends is one
  // that is not cancelled (another client's): its transient starts at the tick, as after
  // `terminate` (paper 2.2.1). Ids neither executing nor waiting (unknown, finished) are ignored.
  const std::deque<QueuedCommand> removed = units.fifo.removeIds(ids);
  units.status.queued = static_cast<uint32_t>(units.fifo.waiting());
  for (const QueuedCommand& q : removed) {
    units.log.post(
        makeReply(Reply::Kind::kCancelled, now, units.status, q.id, q.command.tag, detail));
  }
  if (units.motion.executing() && ids.count(units.motion.id()) != 0) {
    PeriodPlanner(units).finish(Reply::Kind::kTerminated, detail);
    units.log.release(now);
  }
}

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
