#include "yamabico_leg/core/engine/period_planner.h"

#include <algorithm>
#include <cmath>

#include "yamabico_leg/core/number_text.h"

namespace yamabico_leg {
namespace core {
namespace engine {
PeriodPlanner::PeriodPlanner(EngineUnits& units, int signal_budget)
    : units_(units),
      signal_budget_(signal_budget),
      origin_(units.measured.time),
      time_(units.measured.time),
      pose_(units.measured.pose) {}

PeriodPlanner::PeriodPlanner(EngineUnits& units, double time, const PathState& pose,
                             int signal_budget)
    : units_(units), signal_budget_(signal_budget), origin_(time), time_(time), pose_(pose) {}

ConditionModel PeriodPlanner::model() const {
  return ConditionModel(units_.profiler.piece(), pose_, units_.profiler.constantSpeed(),
                        units_.parameters, units_.base);
}

double PeriodPlanner::signalledStatus(Interval interval) const {
  const double offset = signalledValue(interval, pose_);
  return interval == Interval::kSSI ? units_.base.ss(offset) : units_.base.dd(offset);
}

LegVariables PeriodPlanner::cursorStatus() const {
  return units_.statusAt(pose_, units_.profiler.right(), units_.profiler.left());
}

void PeriodPlanner::start(QueuedCommand queued) {
  ExecutingMotion& motion = units_.motion;
  const std::string note = motion.start(std::move(queued), pose_, units_.base, &units_.profiler,
                                        units_.parameters, units_.log.quiet());
  motion.noteStart(time_);
  units_.safety.commandStarted();
  const PathSample sample{time_,
                          pose_.x,
                          pose_.y,
                          units_.base.dd(pose_.theta),
                          units_.profiler.right(),
                          units_.profiler.left(),
                          motion.id(),
                          !units_.profiler.constantSpeed(),
                          true};
  units_.log.plan(
      makeReply(Reply::Kind::kStarted, time_, cursorStatus(), motion.id(), motion.tag(), note),
      sample);
  if (const std::optional<std::string> behind = absoluteStopBehind()) abortBehind(*behind);
}

// An absolute `and stop` target (SS, DD) is only known to be behind the motion at the start
// (doc/semantics.md, and stop; offset targets are rejected when the text is parsed).
std::optional<std::string> PeriodPlanner::absoluteStopBehind() const {
  const ExecutingMotion& motion = units_.motion;
  if (!motion.command().stop) return std::nullopt;
  const TerminatingCondition& c = motion.stopCondition().condition;
  if (c.kind != TerminatingCondition::Kind::kVariable ||
      (c.variable != Variable::kSS && c.variable != Variable::kDD)) {
    return std::nullopt;
  }
  const ConditionModel here = model();
  const double way = here.target(c) - here.value(c, motion.latch(), motion.spin());
  if (std::abs(way) <= kArmTolerance) return std::nullopt;  // reached at once
  const int direction = offsetDirection(motion.command(), c.variable);
  if (direction == (way > 0.0 ? 1 : -1)) return std::nullopt;
  return "and stop: until " + c.describe() + ": the target is behind the motion (" +
         variableName(c.variable) + " is " +
         formatNumber(cursorStatus().value(c.variable), NumberFormat::kShort) +
         (direction == 0 ? " and the command does not move it)"
                         : std::string(" and goes ") + (direction > 0 ? "up)" : "down)"));
}

// ABORTED at its start, the queue CANCELLED (like LegEngine::abort), but the wheels come to rest
// on a controlled ramp at `acceleration` (the idle targets), not a step: the base is trusted.
void PeriodPlanner::abortBehind(const std::string& detail) {
  endAll(Ending{Reply::Kind::kAborted, detail, "cancelled: " + detail, Halt::kIdle});
}

void PeriodPlanner::endAll(const Ending& ending) {
  const ExecutingMotion& motion = units_.motion;
  units_.endAll(
      ending, motion.id(), motion.tag(), {},
      [&](Reply::Kind kind, uint32_t id, const std::string& tag, const std::string& detail) {
        units_.log.plan(makeReply(kind, time_, cursorStatus(), id, tag, detail));
      });
}

void PeriodPlanner::finish(Reply::Kind kind, const std::string& detail,
                           const std::optional<TerminatingCondition>& condition,
                           std::optional<double> stop_miss) {
  ExecutingMotion& motion = units_.motion;
  if (motion.executing()) {
    Reply reply = makeReply(kind, time_, cursorStatus(), motion.id(), motion.tag(), detail);
    reply.condition = condition;
    reply.stop_miss = stop_miss;
    units_.log.plan(std::move(reply));
  }
  if (!units_.fifo.empty()) {
    start(units_.fifo.pop());
  } else if (motion.executing()) {
    motion.idle(&units_.profiler);
  }
}

std::string PeriodPlanner::conditionDetail(const ArmedCondition& armed) const {
  return units_.log.quiet() ? std::string() : armed.condition.describe();
}

std::optional<double> PeriodPlanner::stopMiss() const {
  const ExecutingMotion& motion = units_.motion;
  const ArmedCondition& armed = motion.stopCondition();
  const ConditionModel here = model();
  const double miss =
      here.value(armed.condition, motion.latch(), motion.spin()) - here.target(armed.condition);
  if (std::abs(miss) <= kArmTolerance) return std::nullopt;
  return armed.side * miss > 0 ? std::abs(miss) : -std::abs(miss);
}

// The TERMINATED detail of an `and stop` command at rest, with its miss when the braking distance
// was longer than the way left.
std::string PeriodPlanner::brakeDetail(std::optional<double> stop_miss) const {
  std::string detail = conditionDetail(units_.motion.stopCondition());
  if (units_.log.quiet()) return detail;
  if (stop_miss) {
    detail += " (and stop: at rest " + formatNumber(std::abs(*stop_miss), NumberFormat::kShort) +
              (*stop_miss > 0 ? " past" : " short of") +
              " the target: the braking distance at acceleration " +
              formatNumber(units_.parameters.acceleration, NumberFormat::kShort) +
              " was longer than the way left)";
  }
  return detail;
}

// Bounded without a budget: each pass starts a command from the FIFO, ends one or begins its
// brake (once a command).
void PeriodPlanner::settle() {
  ExecutingMotion& motion = units_.motion;
  for (;;) {
    if (!motion.executing()) {
      if (units_.fifo.empty()) return;
      start(units_.fifo.pop());
      continue;
    }
    if (motion.brakeDone(units_.profiler)) {
      const std::optional<double> miss = stopMiss();
      finish(Reply::Kind::kTerminated, brakeDetail(miss), motion.stopCondition().condition, miss);
      continue;
    }
    const ConditionModel here = model();
    if (const std::optional<std::size_t> i = motion.satisfiedNow(here)) {
      finish(Reply::Kind::kTerminated, conditionDetail(motion.armed()[*i]),
             motion.armed()[*i].condition);
      continue;
    }
    const std::optional<double> t = motion.brakeInstant(here, 0.0);
    if (t && *t == 0.0) {
      motion.beginBrake(&units_.profiler);
      continue;
    }
    return;
  }
}

void PeriodPlanner::advance(double dt) {
  if (dt <= 0.0) return;
  const WheelGeometry g = units_.parameters.geometry();
  const TransientProfiler& profiler = units_.profiler;
  WheelSegment segment;
  segment.start = time_;
  segment.duration = dt;
  segment.right_velocity = g.rightJoint(profiler.right());
  segment.left_velocity = g.leftJoint(profiler.left());
  segment.right_acceleration = g.rightJoint(profiler.rightAcceleration());
  segment.left_acceleration = g.leftJoint(profiler.leftAcceleration());
  units_.written.push_back(segment);
  pose_ = advancePath(pose_, profiler.piece(), g.tread, dt);
  units_.profiler.advance(dt);
  elapsed_ += dt;
  time_ = origin_ + elapsed_;
}

void PeriodPlanner::coalesceSignals() {
  IntervalSignals& signals = units_.signals;
  for (Interval interval : {Interval::kSSI, Interval::kDDI}) {
    const IntervalSignal& signal = signals[interval];
    if (!signal.active) continue;
    // On one piece the value is monotonic except at most one reversal: the net thresholds
    // passed (a lower bound of the crossings when it reverses).
    const double moved = signalledValue(interval, pose_) - signal.reference;
    const double count = std::floor(std::abs(moved) / signal.interval);
    if (!(count >= 1.0)) continue;
    const double threshold = signal.reference + std::copysign(count * signal.interval, moved);
    signals.passed(interval, IntervalSignals::Crossing{0.0, threshold}, time_);
    const ExecutingMotion& motion = units_.motion;
    Reply reply = makeSignalReply(interval, signalledStatus(interval), motion.id(), motion.tag(),
                                  time_, cursorStatus());
    reply.detail = "coalesced " + formatNumber(count) + " signals";
    units_.log.plan(std::move(reply));
  }
}

void PeriodPlanner::plan(double period) {
  ExecutingMotion& motion = units_.motion;
  IntervalSignals& signals = units_.signals;
  units_.written.clear();
  units_.journal.clear();
  settle();
  // The status of the tick instant, before later commands of the period latch anything.
  units_.status = units_.measuredStatus();
  motion.markTick();
  signals.markTick();
  planFor(period);
}

void PeriodPlanner::planToPeriodEnd(double period) {
  planFor((units_.measured.time - origin_) + period);
}

// The period is planned in time since the cursor's origin, not in absolute time: at a year
// (3.2e7 s) the spacing of doubles is 3.7e-9 s, and fl(t + period) - t is 1.6e-9 s longer than
// the period, which summed over the ticks of a transient would run the profiler ahead of the
// clock (doc/architecture.md "Time at a long life").
void PeriodPlanner::planFor(double end) {
  ExecutingMotion& motion = units_.motion;
  IntervalSignals& signals = units_.signals;
  const double tick_time = units_.measured.time;
  const double period = units_.parameters.controlPeriod();
  while (elapsed_ < end) {
    const bool coalescing = signal_budget_ <= 0;
    const double h = std::min(end - elapsed_, units_.profiler.timeToBreakpoint());
    // The earliest event of each kind on this piece; each search stops at the earliest so far.
    const ConditionModel piece = model();
    const std::optional<ExecutingMotion::Reached> condition = motion.firstReached(piece, h);
    double te = condition ? condition->time : h;
    std::optional<IntervalSignals::Crossing> ssi, ddi;
    if (!coalescing) {
      ssi = signals.locate(Interval::kSSI, piece, te);
      if (ssi) te = std::min(te, ssi->time);
      ddi = signals.locate(Interval::kDDI, piece, te);
      if (ddi) te = std::min(te, ddi->time);
    }
    const std::optional<double> brake = motion.brakeInstant(piece, te);
    if (brake) te = std::min(te, *brake);
    // The timeouts of doc/contract.md 7.1 and 7.2 are instants known in advance. Whether the leg
    // moves only changes at an event, so it is decided at the piece's start.
    const double cmd_vel_at =
        std::max(0.0, units_.safety.cmdVelDeadline(units_.parameters) - time_);
    const double brain_at =
        moving(units_.profiler)
            ? std::max(0.0, units_.safety.brainDeadline(units_.parameters) - time_)
            : Safety::kNever;
    te = std::min({te, cmd_vel_at, brain_at});

    const double piece_start = elapsed_;
    if (elapsed_ + te >= end - kSameInstant * period) {
      advance(end - elapsed_);
      elapsed_ = end;
      time_ = origin_ + elapsed_;
    } else {
      advance(te);
    }
    // Handle what was located at this instant, trusting the locator (re-testing the condition
    // at the new state could disagree by rounding and stall). Signals first: an instant may
    // carry both a signal and a termination.
    // At large times (hours of simulated time) te may be below half an ulp of time_, which then
    // does not move although pose and profiler advanced by te: what was located at te is still
    // here (bench/soak.py found the loop stalling forever there at t = 12643 s).
    const double now = std::max(elapsed_ - piece_start, te);
    auto here = [&](double t) { return t <= now + kSameInstant * period; };
    auto signalIfHere = [&](Interval interval, const std::optional<IntervalSignals::Crossing>& c) {
      if (!c || !here(c->time)) return;
      --signal_budget_;
      signals.passed(interval, *c, time_);
      units_.log.plan(makeSignalReply(interval, signalledStatus(interval), motion.id(),
                                      motion.tag(), time_, cursorStatus()));
    };
    if (coalescing) coalesceSignals();
    signalIfHere(Interval::kSSI, ssi);
    signalIfHere(Interval::kDDI, ddi);
    if (condition && here(condition->time)) {
      const ArmedCondition& ended = motion.armed()[condition->index];
      finish(Reply::Kind::kTerminated, conditionDetail(ended), ended.condition);
    } else if (brake && here(*brake)) {
      motion.beginBrake(&units_.profiler);
    }
    timeoutsHere(here(cmd_vel_at), here(brain_at));
    settle();
    // Replies within kSameInstant of the tick are released with it (LegEngine::tick): a command
    // started and ended in that instant (a transient below 1e-12 s) is not the tick's command.
    if (time_ <= tick_time + kSameInstant) {
      units_.status.command_id = motion.id();
      units_.status.queued = static_cast<uint32_t>(units_.fifo.waiting());
      units_.status.mode =
          units_.safety.mode(motion.executing() || !units_.fifo.empty(), units_.profiler);
    }
  }
}

void PeriodPlanner::timeoutsHere(bool cmd_vel, bool brain) {
  const LegParameters& p = units_.parameters;
  if (cmd_vel && units_.safety.velocity()) {
    units_.journal.push_back(units_.record(Timeout::kCmdVel, time_, pose_));
    // A last Twist of zero (a teleop key released) already stopped: nothing to warn of.
    const bool asked_motion =
        units_.profiler.rightTarget() != 0.0 || units_.profiler.leftTarget() != 0.0;
    units_.safety.endVelocity();
    units_.profiler.setTargets(0.0, 0.0);  // uniform deceleration (doc/contract.md 4.3)
    if (asked_motion) {
      units_.log.planNotice(time_, EngineNotice::Kind::kCmdVelTimeout,
                            "cmd_vel: no Twist for " +
                                formatNumber(p.cmd_vel_timeout, NumberFormat::kShort) +
                                " s (cmd_vel_timeout): the wheels decelerate to rest");
    }
  }
  if (brain && moving(units_.profiler) && time_ >= units_.safety.brainDeadline(p) - 1e-12) {
    units_.journal.push_back(units_.record(Timeout::kBrain, time_, pose_));
    units_.log.planNotice(
        time_, EngineNotice::Kind::kBrainTimeout,
        "brain_timeout: nothing from any client for " +
            formatNumber(time_ - units_.safety.lastActivity(), NumberFormat::kShort) +
            " s (brain_timeout " + formatNumber(p.brain_timeout, NumberFormat::kShort) +
            " s): stopping");
    stopHere("brain_timeout");
  }
}

void PeriodPlanner::stopHere(const std::string& detail) {
  endAll(Ending{Reply::Kind::kAborted, detail, detail, Halt::kBrake});
}

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
