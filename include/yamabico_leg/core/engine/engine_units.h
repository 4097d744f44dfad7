// The units of the leg engine together: what LegEngine (the facade) holds, and what predictPath
// copies to run ahead. Each unit owns its own state; this aggregate only adds the measurement of
// the last tick and the status made from it.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "yamabico_leg/core/command_fifo.h"
#include "yamabico_leg/core/engine/control_commands.h"
#include "yamabico_leg/core/engine/coordinate_base.h"
#include "yamabico_leg/core/engine/interval_signals.h"
#include "yamabico_leg/core/engine/motion.h"
#include "yamabico_leg/core/engine/odometry_step.h"
#include "yamabico_leg/core/engine/reply_log.h"
#include "yamabico_leg/core/engine/safety.h"
#include "yamabico_leg/core/engine/world_correction.h"
#include "yamabico_leg/core/leg_parameters.h"
#include "yamabico_leg/core/leg_variables.h"
#include "yamabico_leg/core/odometry.h"
#include "yamabico_leg/core/transient_profiler.h"
#include "yamabico_leg/core/wheel_interface.h"

namespace yamabico_leg {
namespace core {
namespace engine {

// The robot as measured at the last tick.
struct Measurement {
  bool started = false;  // the first tick has read the driver
  double time = 0.0;
  PathState pose;
  double vr = 0.0;  // m/s, wheel surface speeds
  double vl = 0.0;
};

// A point of the period planned at the last tick that planning resumes from: its instant, the
// cursor's pose, and the state of the units that do not journal their own changes by instant (the
// latch and the signal references do). The planner records one at each timeout it acts on
// (doc/contract.md 7.1, 7.2): the one event of a period that changes every unit, and a rare one.
struct PlanRecord {
  Timeout kind;  // the timeout acted on at `time` (a stored record)
  double time;
  PathState pose;
  TransientProfiler profiler;
  ExecutingMotion motion;
  CommandFifo fifo;
  Safety safety;
  std::size_t written;  // segments of the profile before the instant
  uint64_t log_mark;    // ReplyLog::mark() then
  uint32_t next_id;     // commands accepted since are not in `fifo`
};

// Where planning resumes after EngineUnits::rollbackTo.
struct Rollback {
  double time;
  PathState pose;
  std::vector<std::pair<uint32_t, std::string>> never_started;  // {id, tag}, in order
};

// How the wheels come to rest when everything ends (EngineUnits::endAll).
enum class Halt {
  kNone,   // the caller sets new targets (a Twist that preempts the sequence)
  kIdle,   // the idle command's ramp at `acceleration`, in force for the CANCELLED replies
  kBrake,  // a stop (doc/contract.md 7.2): velocity mode ended, both wheels braked together at
           // stop_deceleration whatever `transient` (the path keeps its curvature)
  kStep,   // zero at once, nothing planned any more (a driver fault: the base is not trusted)
};

struct Ending {
  Reply::Kind kind;           // of the executing command: ABORTED, or TERMINATED (a Twist)
  std::string detail;         // of that reply
  std::string cancel_detail;  // of the CANCELLED replies
  Halt halt;
};

// Makes one reply (kind, id, tag, detail) with the caller's instant and status: posted at once
// (a request between ticks) or planned (an event inside the period).
using ReplyOut = std::function<void(Reply::Kind, uint32_t, const std::string&, const std::string&)>;

struct EngineUnits {
  explicit EngineUnits(const LegParameters& p)
      : parameters(p),
        odometry(p.geometry()),
        odometry_step(p.geometry()),
        profiler(p.acceleration, p.transient),
        fifo(p.fifo_capacity) {
    profiler.reset(0.0, 0.0);
  }

  // The status at `pose` with wheel speeds (vr, vl): offsets from the motion's latch, the
  // executing command and the waiting ones.
  LegVariables statusAt(const PathState& pose, double vr, double vl) const;
  LegVariables measuredStatus() const { return statusAt(measured.pose, measured.vr, measured.vl); }

  // The one way everything ends: the executing command (`id`, `tag`; id 0: none) gets
  // ending.kind, then the commands planned to start that never did (`never_started`, {id, tag})
  // and the waiting ones are CANCELLED, in that order; the motion is cleared and the wheels halt
  // as ending.halt says.
  void endAll(const Ending& ending, uint32_t id, const std::string& tag,
              const std::vector<std::pair<uint32_t, std::string>>& never_started,
              const ReplyOut& out);

  // The state here, at the planner's `time` and `pose`, for the journal.
  PlanRecord record(Timeout kind, double time, const PathState& pose) const;
  // The one undo of the period planned at the last tick (doc/architecture.md "Velocity mode and
  // stops"): back to `time` of it, as planned until then. The replies planned since are dropped,
  // the profile is cut there, the latch and signal references are as they were then, and the
  // journal forgets the records since. Without `only` (a request that replaces the plan) the
  // units go back to `time` itself: the replies until then released, the wheels at their speeds
  // then (no transient), the commands planned to start after it returned as never started. With
  // `only` (a request that only takes back a timeout) they go back to the journal's first record
  // of that kind after `time`, and nothing when there is none.
  std::optional<Rollback> rollbackTo(double time, std::optional<Timeout> only = std::nullopt);

  LegParameters parameters;
  Odometry odometry;
  OdometryStep odometry_step;  // covariance, gyro heading
  TransientProfiler profiler;
  CommandFifo fifo;
  ExecutingMotion motion;
  IntervalSignals signals;
  ReplyLog log;
  ControlCommands controls;
  Safety safety;
  WorldCorrection world;            // world_from_odom (doc/frames.md "Frames")
  CoordinateBase base;              // of the path states' s and theta
  std::vector<PlanRecord> journal;  // of the period planned at the last tick, in order
  uint32_t next_id = 1;             // of the next accepted motion command
  Measurement measured;
  LegVariables status;                // at the last tick, with `update`s applied since
  std::vector<WheelSegment> written;  // joint-unit profile written for the current period
};

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
