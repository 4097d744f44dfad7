// The interval signals of `set (SSI, d)` / `set (DDI, a)` (paper 2.2.2 (3)): a SIGNAL each time SS
// (or DD) has moved by the interval from the last signal (or from its value at the set), in
// either direction (doc/semantics.md, interval signals).
#pragma once

#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "yamabico_leg/core/engine/condition_model.h"
#include "yamabico_leg/core/leg_parameters.h"
#include "yamabico_leg/core/leg_variables.h"
#include "yamabico_leg/core/path_integration.h"

namespace yamabico_leg {
namespace core {
namespace engine {

struct IntervalSignal {
  bool active = false;
  double interval = 0.0;
  double reference = 0.0;  // SS (or DD) at the last signal or at the set
};

// SS for SSI, DD for DDI: the path state's offsets (CoordinateBase).
double signalledValue(Interval interval, const PathState& pose);

// At most this many signals a control period at the fastest possible motion (doc/semantics.md,
// interval signals): the smallest interval `set` accepts.
constexpr double kMaxSignalsPerPeriod = 100.0;
// SSI: max_wheel_speed * period / 100 (m); DDI: (2 * max_wheel_speed / tread) * period / 100
// (rad), the fastest spin.
double minimumSignalInterval(Interval interval, const LegParameters& parameters);
// Why `set (interval, every)` is rejected for these parameters, or nothing.
std::optional<std::string> checkSignalInterval(Interval interval, double every,
                                               const LegParameters& parameters);

class IntervalSignals {
 public:
  const IntervalSignal& operator[](Interval interval) const { return now_[index(interval)]; }

  // `set`: signals every `interval` from `pose`'s value on.
  void set(Interval interval, double every, const PathState& pose);
  void reset(Interval interval);

  // A threshold crossing located on a piece.
  struct Crossing {
    double time = 0.0;
    double threshold = 0.0;  // reference +- interval
  };
  // The first crossing of the interval's next threshold (either side) in [0, h] of the piece.
  std::optional<Crossing> locate(Interval interval, const ConditionModel& model, double h) const;
  // The signal at `crossing` was made: the next interval counts from its exact threshold (not
  // from the value reached), so signals do not drift.
  void passed(Interval interval, const Crossing& crossing);
  // As passed(), at `time` of the period planned since the tick (for rollbackTo).
  void passed(Interval interval, const Crossing& crossing, double time);

  // The one undo of the references: markTick() forgets the passes before the tick; rollbackTo(t)
  // undoes the passes after `t` of the period planned since (a pass without an instant counts as
  // the latest), rollback() every one of them: the references of the tick instant, to which an
  // abort between ticks returns (doc/semantics.md
  // "Aborts").
  void markTick() { passes_.clear(); }
  void rollback() { rollbackTo(-std::numeric_limits<double>::infinity()); }
  void rollbackTo(double time);
  // `update` of SS (DD) moves the references with the value (a coordinate shift).
  void shift(Interval interval, double delta);

 private:
  static std::size_t index(Interval interval) { return interval == Interval::kSSI ? 0 : 1; }

  std::array<IntervalSignal, 2> now_{};
  struct Pass {
    double time = 0.0;
    std::size_t index = 0;
    double before = 0.0;  // the reference before the pass
  };
  std::vector<Pass> passes_;  // since the tick
};

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
