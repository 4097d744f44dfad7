#include "yamabico_leg/core/engine/engine_units.h"

#include <algorithm>
#include <cmath>

#include "yamabico_leg/core/engine/period_planner.h"
#include "yamabico_leg/core/path_integration.h"

namespace yamabico_leg {
namespace core {
namespace engine {

LegVariables EngineUnits::statusAt(const PathState& pose, double vr, double vl) const {
  const Latch& latch = motion.latch();
  LegVariables st;
  st.xx = pose.x;
  st.yy = pose.y;
  st.dd = base.dd(pose.theta);
  st.ss = base.ss(pose.s);
  st.xxo = pose.x - latch.x0;
  st.yyo = pose.y - latch.y0;
  st.ddo = pose.theta - latch.d0;
  st.sso = pose.s - latch.s0;
  st.vr = vr;
  st.vl = vl;
  st.str = std::abs(vr - vl) <= kStraightTolerance;
  st.cns = profiler.constantSpeed();
  st.command_id = motion.id();
  st.queued = static_cast<uint32_t>(fifo.waiting());
  st.mode = safety.mode(motion.executing() || !fifo.empty(), profiler);
  st.emergency_stop = safety.locked();
  return st;
}

void EngineUnits::endAll(const Ending& ending, uint32_t id, const std::string& tag,
                         const std::vector<std::pair<uint32_t, std::string>>& never_started,
                         const ReplyOut& out) {
  if (id != 0) out(ending.kind, id, tag, ending.detail);
  motion.clear();
  if (ending.halt == Halt::kIdle) profiler.setTargets(0.0, 0.0);
  for (const auto& [started_id, started_tag] : never_started) {
    out(Reply::Kind::kCancelled, started_id, started_tag, ending.cancel_detail);
  }
  while (!fifo.empty()) {
    const QueuedCommand q = fifo.pop();
    out(Reply::Kind::kCancelled, q.id, q.command.tag, ending.cancel_detail);
  }
  switch (ending.halt) {
    case Halt::kBrake:
      safety.beginStop();
      profiler.setTargets(0.0, 0.0, parameters.stopDeceleration(), TransientMode::kSynchronized);
      break;
    case Halt::kStep:
      profiler.reset(0.0, 0.0);
      written.clear();
      journal.clear();
      safety.endVelocity();
      break;
    case Halt::kNone:
    case Halt::kIdle:
      break;
  }
}

PlanRecord EngineUnits::record(Timeout kind, double time, const PathState& pose) const {
  return PlanRecord{kind, time,   pose,           profiler,   motion,
                    fifo, safety, written.size(), log.mark(), next_id};
}

std::optional<Rollback> EngineUnits::rollbackTo(double time, std::optional<Timeout> only) {
  constexpr double kSameInstant = PeriodPlanner::kSameInstant;
  Rollback back{time, measured.pose, {}};
  uint64_t log_mark = 0;  // a request drops every reply planned after its instant
  std::size_t kept = 0;   // segments of the profile
  if (only) {
    auto it = std::find_if(journal.begin(), journal.end(), [&](const PlanRecord& r) {
      return r.kind == *only && r.time > time + kSameInstant;
    });
    if (it == journal.end()) return std::nullopt;
    PlanRecord r = std::move(*it);
    journal.erase(it, journal.end());
    log_mark = r.log_mark;
    kept = r.written;
    profiler = r.profiler;
    motion = std::move(r.motion);
    // The commands accepted since the record wait behind those it held.
    for (const QueuedCommand& q : fifo.commands()) {
      if (q.id >= r.next_id) r.fifo.push(q);
    }
    fifo = std::move(r.fifo);
    // What the requests since changed: the watchdog's input and the end of velocity mode.
    const bool velocity = safety.velocity();
    const double activity = safety.lastActivity();
    safety = r.safety;
    safety.activity(activity);
    if (!velocity) safety.endVelocity();
    // The record's motion holds the latch of its instant.
    signals.rollbackTo(r.time);
    back.time = r.time;
    back.pose = r.pose;
  } else {
    journal.clear();
    log.release(time + kSameInstant);
    // The profile as planned until `time` (joint units), followed piece by piece from the tick.
    const WheelGeometry g = parameters.geometry();
    double vr = profiler.right(), vl = profiler.left();
    if (measured.started) {
      vr = measured.vr;
      vl = measured.vl;
      for (WheelSegment& segment : written) {
        const double dt = std::min(segment.duration, time - segment.start);
        if (dt <= 0.0) break;
        WheelSpeedPiece piece;
        piece.right = SpeedPolynomial{g.rightSurface(segment.right_velocity),
                                      g.rightSurface(segment.right_acceleration), 0.0};
        piece.left = SpeedPolynomial{g.leftSurface(segment.left_velocity),
                                     g.leftSurface(segment.left_acceleration), 0.0};
        back.pose = advancePath(back.pose, piece, g.tread, dt);
        vr = g.rightSurface(segment.right_velocity + segment.right_acceleration * dt);
        vl = g.leftSurface(segment.left_velocity + segment.left_acceleration * dt);
        segment.duration = dt;
        ++kept;
      }
    }
    profiler.reset(vr, vl);
    motion.rollbackLatchTo(time + kSameInstant);
    signals.rollbackTo(time + kSameInstant);
  }
  back.never_started = log.dropSince(log_mark);
  written.resize(kept);
  return back;
}

}  // namespace engine

}  // namespace core
}  // namespace yamabico_leg
