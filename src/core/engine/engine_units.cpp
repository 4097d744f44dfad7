#include "yamabico_leg/core/engine/engine_units.h"

#include <cmath>

namespace yamabico_leg {
namespace core {
namespace engine {

LegVariables EngineUnits::statusAt(const PathState& pose, double vr, double vl) const {
  const Latch& latch = motion.latch();
  LegVariables st;
  st.xx = pose.x;
  st.yy = pose.y;
  st.dd = pose.theta;
  st.ss = pose.s;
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

}  // namespace engine

}  // namespace core
}  // namespace yamabico_leg
