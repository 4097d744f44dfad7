// The executing motion command (paper 2.2): its wheel targets, the references it latches, its
// armed terminating conditions and its `and stop` brake. Between commands the leg executes the
// idle `gostraight in 0`, which never ends (id 0).
#pragma once

#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "yamabico_leg/core/command_fifo.h"
#include "yamabico_leg/core/engine/condition_model.h"
#include "yamabico_leg/core/leg_parameters.h"
#include "yamabico_leg/core/transient_profiler.h"

namespace yamabico_leg {
namespace core {
namespace engine {

class ExecutingMotion {
 public:
  // 0 while idle.
  uint32_t id() const { return id_; }
  bool executing() const { return id_ != 0; }
  const MotionCommand& command() const { return command_; }
  const std::string& tag() const { return command_.tag; }
  // `speed` conditions look at the right wheel for spin, at the centre otherwise (paper 2.2.1).
  bool spin() const { return id_ != 0 && command_.operation == Operation::kSpin; }

  // Starts `queued` at `pose` (s and theta offsets from `base`): latches the references of the
  // variables its operation affects, sets the wheel targets (scaled to max_wheel_speed) and arms
  // its conditions. Returns the speed-limit note ("" when not limited; always "" when `quiet`).
  std::string start(QueuedCommand queued, const PathState& pose, const CoordinateBase& base,
                    TransientProfiler* profiler, const LegParameters& parameters, bool quiet);
  // The idle command: brake to rest, no conditions.
  void idle(TransientProfiler* profiler);
  // Abort: no command, nothing armed (the latch stays).
  void clear();

  const std::vector<ArmedCondition>& armed() const { return armed_; }
  // Index of a condition satisfied at t = 0 of the piece, or nothing.
  std::optional<std::size_t> satisfiedNow(const ConditionModel& model) const;
  // The earliest condition reached in [0, h] of the piece: its index and instant.
  struct Reached {
    std::size_t index = 0;
    double time = 0.0;
  };
  std::optional<Reached> firstReached(const ConditionModel& model, double h) const;

  // `and stop` (doc/semantics.md "`and stop`"): the instant in [0, h] to start braking, nothing
  // without `and stop` or once braking.
  std::optional<double> brakeInstant(const ConditionModel& model, double h) const;
  void beginBrake(TransientProfiler* profiler);
  // Braking and at rest: the command is done.
  bool brakeDone(const TransientProfiler& profiler) const {
    return braking_ && profiler.constantSpeed();
  }
  const ArmedCondition& stopCondition() const { return armed_[static_cast<std::size_t>(stop_)]; }

  const Latch& latch() const { return latch_; }
  // The one undo of the latch: markTick() keeps the latch of the tick instant and forgets the
  // starts before; noteStart() records each start of the period planned since; rollbackLatchTo(t)
  // returns to the latch in force at `t` of that period, rollback() to the tick's (an abort
  // between ticks, doc/semantics.md "Aborts").
  void markTick() {
    tick_latch_ = latch_;
    starts_.clear();
  }
  void rollback() { rollbackLatchTo(-std::numeric_limits<double>::infinity()); }
  // A command started at `time` of the period planned since the tick (after start()).
  void noteStart(double time) { starts_.push_back(LatchAt{time, latch_}); }
  // The latch in force at `time` of that period: of the last command started by then.
  void rollbackLatchTo(double time) {
    latch_ = tick_latch_;
    for (const LatchAt& s : starts_) {
      if (s.time <= time) latch_ = s.latch;
    }
  }
  // `update` moves a reference with its value (a coordinate shift), now and at the tick.
  void shiftLatch(double Latch::*reference, double delta) {
    latch_.*reference += delta;
    tick_latch_.*reference += delta;
    for (LatchAt& s : starts_) s.latch.*reference += delta;
  }

 private:
  bool skipped(std::size_t i) const { return braking_ && static_cast<int>(i) == stop_; }

  uint32_t id_ = 0;
  MotionCommand command_;
  std::vector<ArmedCondition> armed_;
  int stop_ = -1;  // index into `armed_` of the `and stop` condition
  bool braking_ = false;
  Latch latch_;
  Latch tick_latch_;
  struct LatchAt {
    double time = 0.0;
    Latch latch;
  };
  std::vector<LatchAt> starts_;  // since the tick (capacity kept: no allocation per tick)
};

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
