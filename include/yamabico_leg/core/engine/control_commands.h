// The control commands of paper 2.2.2, which bypass the FIFO: `get` and `update` act at once;
// `set`, `reset`, `terminate` and `cancel` wait for the start of the next tick and act there in
// order (doc/semantics.md "Control commands").
#pragma once

#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "yamabico_leg/core/engine/condition_model.h"
#include "yamabico_leg/core/engine/coordinate_base.h"
#include "yamabico_leg/core/leg_variables.h"
#include "yamabico_leg/core/motion_command.h"
#include "yamabico_leg/core/path_integration.h"
#include "yamabico_leg/core/pose2.h"

namespace yamabico_leg {
namespace core {
namespace engine {

struct EngineUnits;

// An updatable coordinate (paper: <variable 2>) and every field an `update` of it shifts: the
// pose, the latched reference (so the offset does not jump), the status, and the interval whose
// signals count along it.
struct Coordinate {
  Variable variable;
  double PathState::*pose;
  double Latch::*reference;
  double LegVariables::*status;
  std::optional<Interval> signal;
};
// XX YY DD SS; nothing for the other variables.
const Coordinate* coordinateOf(Variable variable);
// The planar pose of a path state (x, y, theta), its heading absolute (DD).
inline Pose2 worldPoseOf(const PathState& state, const CoordinateBase& base) {
  return Pose2{state.x, state.y, base.dd(state.theta)};
}

class ControlCommands {
 public:
  // `get`: the value now, with its VALUE reply.
  static double get(EngineUnits& units, Variable variable);
  // `update` (doc/semantics.md, update): a coordinate correction, not motion. The value is
  // written; the references, the interval signals and the statuses of planned replies move by
  // the same delta.
  // An update of XX YY or DD also moves the world correction (WorldCorrection::moved), so that
  // the odometry pose does not move. `reply`: the VALUE reply `update`.
  static void update(EngineUnits& units, Variable variable, double value, bool reply = true);
  // Moves the whole metres of s and the whole turns of theta into the base (CoordinateBase)
  // once they pass kRebaseAt: every offset along them shifts, nothing absolute changes.
  static void rebase(EngineUnits& units);
  // The localizer's `world_from_odom` (world_from_tf): the world pose follows it as one update of
  // XX YY DD (latches, signals and planned replies move with it), without replies; then the
  // correction is `world_from_odom` itself.
  static void followWorld(EngineUnits& units, const Pose2& world_from_odom);

  // set, reset, terminate, cancel: until the next tick. `next_id`: cancel removes only the
  // commands accepted before it.
  void defer(const ControlCommand& command, uint32_t next_id) {
    deferred_.push_back(Deferred{command, next_id, {}, {}});
  }
  // LegEngine::cancelCommands: the commands `ids`, until the next tick (in order with the others).
  void deferCancelIds(std::set<uint32_t> ids, std::string detail) {
    Deferred d;
    d.by_ids = true;
    d.ids = std::move(ids);
    d.detail = std::move(detail);
    deferred_.push_back(std::move(d));
  }
  bool empty() const { return deferred_.empty(); }
  // At the tick instant, before planning: applies the deferred commands in order.
  static void applyDeferred(EngineUnits& units);

 private:
  struct Deferred {
    ControlCommand command;
    uint32_t next_id = 0;
    std::set<uint32_t> ids;  // by_ids: the commands to end
    std::string detail;      // by_ids: the detail of their replies
    bool by_ids = false;
  };
  // The commands of `ids` that are waiting CANCELLED, then the executing one TERMINATED (the next
  // waiting command starts at once, as after `terminate`); nothing else is touched.
  static void cancelIds(EngineUnits& units, const std::set<uint32_t>& ids,
                        const std::string& detail);
  std::vector<Deferred> deferred_;
};

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
