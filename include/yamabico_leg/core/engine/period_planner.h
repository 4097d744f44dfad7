// Plans one control period [t, t + T] piece by piece (constant wheel accelerations on each
// piece), locating every event (terminating condition, interval signal, `and stop` brake instant)
// at its exact instant and switching commands there, so the next transient starts at that instant
// (paper 2.2; doc/semantics.md, terminating conditions). The planning cursor is this object's own:
// it lives for one call.
#pragma once

#include <optional>
#include <string>

#include "yamabico_leg/core/engine/engine_units.h"

namespace yamabico_leg {
namespace core {
namespace engine {

class PeriodPlanner {
 public:
  // Events at most this far apart are one instant.
  static constexpr double kSameInstant = 1e-12;
  // A safety net against a signal storm in one period (`set` rejects intervals too small for
  // the rate, doc/semantics.md, interval signals; predictPath plans with longer periods): past
  // this many signals, the rest of the period's signals are coalesced, one SIGNAL reply a piece
  // with their count ("coalesced 123 signals"). The wheel profile and the terminating
  // conditions are never cut.
  static constexpr int kMaxEventsPerPeriod = 100000;

  // A cursor at the measured pose and time of the last tick; at most `signal_budget` signal
  // replies one by one in the period.
  explicit PeriodPlanner(EngineUnits& units, int signal_budget = kMaxEventsPerPeriod);
  // A cursor at `time` and `pose` inside the period planned at the last tick (a request taken
  // between ticks, doc/architecture.md "Velocity mode and stops").
  PeriodPlanner(EngineUnits& units, double time, const PathState& pose,
                int signal_budget = kMaxEventsPerPeriod);

  // Plans [time, time + period]: fills units.written with the wheel profile, moves the motion,
  // signals and profiler to the period's end and plans the replies of its events. Also sets
  // units.status to the tick instant's and marks the tick for an abort's rollback.
  void plan(double period);
  // From the cursor to the end of the period planned at the last tick (measured time + `period`):
  // the rest of the period, appended to units.written.
  void planToPeriodEnd(double period);
  // A stop at the cursor (doc/contract.md 7.2): the executing command ABORTED and the waiting ones
  // CANCELLED with `detail`, velocity mode ended, both wheels braked to rest together at
  // stop_deceleration (synchronized whatever `transient`: the path keeps its curvature).
  void stopHere(const std::string& detail);
  // Ends the executing command with a reply of `kind` and starts the next one (or idles). A
  // TERMINATED by a condition names it in `condition` (and the `and stop` miss in `stop_miss`).
  void finish(Reply::Kind kind, const std::string& detail,
              const std::optional<TerminatingCondition>& condition = std::nullopt,
              std::optional<double> stop_miss = std::nullopt);

 private:
  ConditionModel model() const;
  LegVariables cursorStatus() const;
  // SS (SSI) or DD (DDI) at the cursor, absolute: a SIGNAL reply's value.
  double signalledStatus(Interval interval) const;
  void start(QueuedCommand queued);
  // Why the started command's absolute `and stop` target can never be reached, or nothing.
  std::optional<std::string> absoluteStopBehind() const;
  void abortBehind(const std::string& detail);
  // EngineUnits::endAll at the cursor, the replies planned with the cursor's status.
  void endAll(const Ending& ending);
  // Processes everything that happens at the cursor's instant until nothing more does.
  void settle();
  void advance(double dt);
  // From the cursor to `end` seconds after its origin.
  void planFor(double end);
  // The timeouts located at the cursor's instant (`due`: which), acted on in order.
  void timeoutsHere(bool cmd_vel, bool brain);
  // Budget exhausted: the thresholds the piece just planned has passed, as one reply an interval.
  void coalesceSignals();
  std::string conditionDetail(const ArmedCondition& armed) const;
  // The signed distance past its target (< 0: short of it) of an `and stop` command at rest,
  // when more than kArmTolerance.
  std::optional<double> stopMiss() const;
  std::string brakeDetail(std::optional<double> stop_miss) const;

  EngineUnits& units_;
  int signal_budget_;
  double origin_;         // s, the cursor's time at construction
  double elapsed_ = 0.0;  // s since origin_: what the pieces advanced, summed at small magnitude
  double time_;           // origin_ + elapsed_
  PathState pose_;
};

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
