// The leg engine: paper section 2.2 with SPEC section 4's decisions. One tick plans the coming
// control period piece by piece (constant wheel accelerations on each piece), locating every
// event (terminating condition, interval signal, `and stop` brake instant) at its exact instant
// and switching commands there, so the next transient starts at that instant.
#include "yamabico_leg/core/leg_engine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "yamabico_leg/core/command_fifo.h"
#include "yamabico_leg/core/command_parser.h"
#include "yamabico_leg/core/event_locator.h"
#include "yamabico_leg/core/ideal_encoders.h"
#include "yamabico_leg/core/kinematic_simulator.h"
#include "yamabico_leg/core/odometry.h"
#include "yamabico_leg/core/path_integration.h"
#include "yamabico_leg/core/transient_profiler.h"

namespace yamabico_leg {
namespace core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// SPEC 4.4: a value within this of its target when the condition is armed is satisfied at once.
constexpr double kArmTolerance = 1e-9;
// Events at most this far apart are one instant.
constexpr double kSameInstant = 1e-12;
// A safety net against a pathological event storm in one period (e.g. SSI = 1e-12 m).
constexpr int kMaxEventsPerTick = 100000;

std::string shortNumber(double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.6g", value);
  return buffer;
}

struct ArmedCondition {
  TerminatingCondition condition;
  int side = +1;  // +1: satisfied when the value reaches >= k; -1: <= k (SPEC 4.4)
};

struct Executing {
  uint32_t id = 0;  // 0: the idle `gostraight in 0`, which never ends (paper 2.2)
  MotionCommand command;
  std::vector<ArmedCondition> armed;
  int stop_condition = -1;  // index into `armed` of the `and stop` condition
  bool braking = false;
};

// Reference values latched at the start of the most recent command affecting each (SPEC 2).
struct Latch {
  double x0 = 0.0, y0 = 0.0, d0 = 0.0, s0 = 0.0;
};

struct IntervalSignal {
  bool active = false;
  double interval = 0.0;
  double reference = 0.0;  // SS (or DD) at the last signal or at the set
};

struct Deferred {
  ControlCommand command;
  uint32_t next_id = 0;  // ids below this were accepted before it (cancel removes only those)
};

// An event reply planned inside the period, released once its instant has passed.
struct Pending {
  Reply reply;
  bool has_sample = false;
  PathSample sample;
};

}  // namespace

struct LegEngine::State {
  explicit State(const LegParameters& p)
      : parameters(p),
        odometry(p.tread, p.wheel_radius),
        profiler(p.acceleration, p.transient),
        fifo(p.fifo_capacity) {}

  LegParameters parameters;
  Odometry odometry;
  TransientProfiler profiler;
  CommandFifo fifo;
  Executing current;
  uint32_t next_id = 1;
  uint32_t executing_id = 0;  // the executing command as far as released replies tell
  std::string executing_tag;

  bool started = false;
  double time = 0.0;         // of the last tick
  PathState pose;            // measured, at `time`
  double measured_vr = 0.0;  // m/s, at `time`
  double measured_vl = 0.0;
  Latch latch;
  IntervalSignal ssi;
  IntervalSignal ddi;
  // The latch and signal references at the tick instant, before the plan of the period moved
  // them: an abort between ticks returns to them (the rest of the plan has not happened).
  Latch tick_latch;
  IntervalSignal tick_ssi;
  IntervalSignal tick_ddi;
  LegVariables status;
  std::vector<WheelSegment> written;  // joint-unit profile written for the current period
  std::vector<Deferred> deferred;
  std::vector<Pending> pending;
  std::vector<Reply> replies;
  std::vector<PathSample> samples;
  WheelCommand command_out;  // reused by tick() (no allocation per tick)
  bool quiet = false;        // predictPath's copy: no reply texts, replies dropped

  // --- planning cursor (valid inside plan()) ---
  double tau = 0.0;
  PathState cursor;
};

namespace {

using State = LegEngine::State;

}  // namespace

// ------------------------------------------------------------------------------------------------
// Helpers over the state. Kept as free functions of State so predictPath() can run a copy.

namespace {

LegVariables statusAt(const State& s, const PathState& pose, double vr, double vl) {
  LegVariables st;
  st.xx = pose.x;
  st.yy = pose.y;
  st.dd = pose.theta;
  st.ss = pose.s;
  st.xxo = pose.x - s.latch.x0;
  st.yyo = pose.y - s.latch.y0;
  st.ddo = pose.theta - s.latch.d0;
  st.sso = pose.s - s.latch.s0;
  st.vr = vr;
  st.vl = vl;
  st.str = std::abs(vr - vl) <= kStraightTolerance;
  st.cns = s.profiler.constantSpeed();
  st.command_id = s.current.id;
  st.queued = static_cast<uint32_t>(s.fifo.waiting());
  return st;
}

LegVariables cursorStatus(const State& s) {
  return statusAt(s, s.cursor, s.profiler.right(), s.profiler.left());
}

void emit(State& s, Reply reply) {
  Pending p;
  p.reply = std::move(reply);
  s.pending.push_back(std::move(p));
}

Reply makeReply(const State& s, Reply::Kind kind, uint32_t id, const std::string& tag,
                const std::string& detail) {
  Reply r;
  r.kind = kind;
  r.command_id = id;
  r.tag = tag;
  r.detail = detail;
  r.time = s.tau;
  r.status = cursorStatus(s);
  return r;
}

// Centre speed for gostraight/turn, right wheel speed for spin (paper 2.2.1 (5)).
bool usesRightWheelSpeed(const Executing& e) {
  return e.id != 0 && e.command.operation == Operation::kSpin;
}

// The value of a condition's quantity as a quadratic in the piece's local time, for everything
// except XX YY XXO YYO (which are not polynomial).
bool conditionQuadratic(const State& s, const TerminatingCondition& c, Quadratic* q) {
  const WheelSpeedPiece piece = s.profiler.piece();
  const double vr0 = piece.right.c0, ar = piece.right.c1;
  const double vl0 = piece.left.c0, al = piece.left.c1;
  const double tread = s.parameters.tread;
  if (c.kind == TerminatingCondition::Kind::kSpeed) {
    if (usesRightWheelSpeed(s.current)) {
      *q = {0.0, ar, vr0};
    } else {
      *q = {0.0, 0.5 * (ar + al), 0.5 * (vr0 + vl0)};
    }
    return true;
  }
  const Quadratic ss{0.25 * (ar + al), 0.5 * (vr0 + vl0), s.cursor.s};
  const Quadratic dd{0.5 * (ar - al) / tread, (vr0 - vl0) / tread, s.cursor.theta};
  switch (c.variable) {
    case Variable::kSS:
      *q = ss;
      return true;
    case Variable::kSSO:
      *q = {ss.a, ss.b, ss.c - s.latch.s0};
      return true;
    case Variable::kDD:
      *q = dd;
      return true;
    case Variable::kDDO:
      *q = {dd.a, dd.b, dd.c - s.latch.d0};
      return true;
    case Variable::kVR:
      *q = {0.0, ar, vr0};
      return true;
    case Variable::kVL:
      *q = {0.0, al, vl0};
      return true;
    default:
      return false;
  }
}

// Current value of a condition's quantity at the cursor.
double conditionValue(const State& s, const TerminatingCondition& c) {
  Quadratic q;
  if (conditionQuadratic(s, c, &q)) return q.c;
  const LegVariables st = cursorStatus(s);
  return st.value(c.variable);
}

// First instant in [0, h] of the piece at which the armed condition holds.
std::optional<double> locateCondition(const State& s, const ArmedCondition& armed, double h) {
  const TerminatingCondition& c = armed.condition;
  const WheelSpeedPiece piece = s.profiler.piece();
  switch (c.kind) {
    case TerminatingCondition::Kind::kConstantSpeed:
      if (s.profiler.constantSpeed()) return 0.0;
      return std::nullopt;  // becomes true only at a breakpoint, i.e. at the start of a piece
    case TerminatingCondition::Kind::kStraight: {
      // |d(t)| <= tolerance with d = VR - VL linear on the piece.
      const double d0 = piece.right.c0 - piece.left.c0;
      const double d1 = piece.right.c1 - piece.left.c1;
      if (std::abs(d0) <= kStraightTolerance) return 0.0;
      if (d0 * d1 >= 0.0) return std::nullopt;
      // Aim at half the band: the first instant of |d| <= tolerance is at most
      // 0.5e-9 / |d'| earlier, and rounding cannot leave the located instant outside the band.
      const double t = (std::abs(d0) - 0.5 * kStraightTolerance) / std::abs(d1);
      if (t <= h) return t;
      return std::nullopt;
    }
    default:
      break;
  }
  Quadratic q;
  if (conditionQuadratic(s, c, &q)) return firstReach(q, c.value, armed.side, h);
  // XX YY XXO YYO: a bracketed root of the integrated position.
  const bool is_x = c.variable == Variable::kXX || c.variable == Variable::kXXO;
  const double offset = c.variable == Variable::kXXO   ? s.latch.x0
                        : c.variable == Variable::kYYO ? s.latch.y0
                                                       : 0.0;
  const double now = (is_x ? s.cursor.x : s.cursor.y) - offset;
  // Cheap reject: the position cannot move more than the top speed times h.
  const double vmax = 0.5 * (std::max(std::abs(piece.right.c0), std::abs(piece.right.at(h))) +
                             std::max(std::abs(piece.left.c0), std::abs(piece.left.at(h))));
  if (armed.side * (now - c.value) + vmax * h < -kReachTolerance) return std::nullopt;
  const double tread = s.parameters.tread;
  const PathState start = s.cursor;
  auto g = [&](double t) {
    const PathState p = advancePath(start, piece, tread, t);
    return armed.side * (((is_x ? p.x : p.y) - offset) - c.value);
  };
  return firstNonNegative(g, h, 8);
}

// Displacement (SS-like or DD-like) still to come if both wheels brake to rest now from (vr, vl).
double brakingDisplacement(const State& s, double vr, double vl, bool angular,
                           double acceleration) {
  double dr, dl;
  if (s.parameters.transient == TransientMode::kSynchronized) {
    const double t = std::max(std::abs(vr), std::abs(vl)) / acceleration;
    dr = 0.5 * vr * t;
    dl = 0.5 * vl * t;
  } else {
    dr = 0.5 * vr * std::abs(vr) / acceleration;
    dl = 0.5 * vl * std::abs(vl) / acceleration;
  }
  return angular ? (dr - dl) / s.parameters.tread : 0.5 * (dr + dl);
}

bool isAngular(Variable v) { return v == Variable::kDD || v == Variable::kDDO; }

// `and stop` (SPEC 4.6): f(t) = remaining - braking displacement along the armed side; the brake
// instant is where it reaches 0.
std::optional<double> locateBrake(const State& s, double h) {
  const ArmedCondition& armed = s.current.armed[s.current.stop_condition];
  Quadratic q;
  conditionQuadratic(s, armed.condition, &q);
  const bool angular = isAngular(armed.condition.variable);
  const WheelSpeedPiece piece = s.profiler.piece();
  const double a = s.parameters.acceleration;
  auto g = [&](double t) {
    const double remaining = armed.side * (armed.condition.value - q.at(t));
    const double braking =
        armed.side * brakingDisplacement(s, piece.right.at(t), piece.left.at(t), angular, a);
    return braking - remaining;  // >= 0: time to brake
  };
  return firstNonNegative(g, h, 4);
}

void addSegment(State& s, double duration) {
  if (duration <= 0.0) return;
  const double r = s.parameters.wheel_radius;
  WheelSegment seg;
  seg.start = s.tau;
  seg.duration = duration;
  seg.right_velocity = s.profiler.right() / r;
  seg.left_velocity = s.profiler.left() / r;
  seg.right_acceleration = s.profiler.rightAcceleration() / r;
  seg.left_acceleration = s.profiler.leftAcceleration() / r;
  s.written.push_back(seg);
}

void advance(State& s, double dt) {
  if (dt <= 0.0) return;
  addSegment(s, dt);
  s.cursor = advancePath(s.cursor, s.profiler.piece(), s.parameters.tread, dt);
  s.profiler.advance(dt);
  s.tau += dt;
}

// Target wheel speeds of a command (paper 2.2.1 (1)-(3)), scaled to the wheel speed limit with
// one factor so the path's shape is kept (SPEC 4.2).
void targetSpeeds(const State& s, const MotionCommand& c, double* rts, double* lts,
                  std::string* note) {
  const double dt = s.parameters.halfTread();
  const double v = c.speed;
  switch (c.operation) {
    case Operation::kGoStraight:
      *rts = v;
      *lts = v;
      break;
    case Operation::kTurn:
      *rts = (c.radius + dt) / c.radius * v;
      *lts = (c.radius - dt) / c.radius * v;
      break;
    case Operation::kSpin:
      *rts = v;
      *lts = -v;
      break;
  }
  const double top = std::max(std::abs(*rts), std::abs(*lts));
  const double limit = s.parameters.max_wheel_speed;
  if (top > limit) {
    const double factor = limit / top;
    *note = "speed limited: wheel targets " + shortNumber(*rts) + ", " + shortNumber(*lts) +
            " m/s scaled by " + shortNumber(factor) + " to max_wheel_speed " + shortNumber(limit) +
            " m/s";
    *rts *= factor;
    *lts *= factor;
  }
}

void startIdle(State& s) {
  s.current = Executing{};
  s.profiler.setTargets(0.0, 0.0);
}

void startCommand(State& s, QueuedCommand q) {
  s.current = Executing{};
  s.current.id = q.id;
  s.current.command = std::move(q.command);
  const MotionCommand& c = s.current.command;
  // Latch the references of the variables this command affects (SPEC 2).
  switch (c.operation) {
    case Operation::kGoStraight:
      s.latch.x0 = s.cursor.x;
      s.latch.y0 = s.cursor.y;
      s.latch.s0 = s.cursor.s;
      break;
    case Operation::kTurn:
      s.latch.x0 = s.cursor.x;
      s.latch.y0 = s.cursor.y;
      s.latch.d0 = s.cursor.theta;
      s.latch.s0 = s.cursor.s;
      break;
    case Operation::kSpin:
      s.latch.d0 = s.cursor.theta;
      break;
  }
  double rts = 0.0, lts = 0.0;
  std::string note;
  targetSpeeds(s, c, &rts, &lts, &note);
  s.profiler.setTargets(rts, lts);
  for (const TerminatingCondition& tc : c.until) {
    ArmedCondition armed;
    armed.condition = tc;
    if (tc.kind == TerminatingCondition::Kind::kVariable ||
        tc.kind == TerminatingCondition::Kind::kSpeed) {
      // Armed on the side of the value at the start (SPEC 4.4).
      const double v0 = conditionValue(s, tc);
      armed.side = v0 < tc.value ? +1 : -1;
      if (std::abs(v0 - tc.value) <= kArmTolerance) armed.side = 0;  // satisfied at once
    }
    s.current.armed.push_back(armed);
  }
  if (c.stop) s.current.stop_condition = 0;
  Reply r = makeReply(s, Reply::Kind::kStarted, s.current.id, c.tag, note);
  emit(s, std::move(r));
  Pending& p = s.pending.back();
  p.has_sample = true;
  p.sample = PathSample{s.tau,
                        s.cursor.x,
                        s.cursor.y,
                        s.cursor.theta,
                        s.profiler.right(),
                        s.profiler.left(),
                        s.current.id,
                        !s.profiler.constantSpeed(),
                        true};
}

// Ends the executing command with `detail` and starts the next one (or idles).
void finishCurrent(State& s, Reply::Kind kind, const std::string& detail) {
  if (s.current.id != 0) {
    emit(s, makeReply(s, kind, s.current.id, s.current.command.tag, detail));
  }
  if (!s.fifo.empty()) {
    startCommand(s, s.fifo.pop());
  } else if (s.current.id != 0) {
    startIdle(s);
  }
}

// Index of a condition of the executing command satisfied right now, or -1.
int satisfiedNow(const State& s) {
  for (std::size_t i = 0; i < s.current.armed.size(); ++i) {
    const ArmedCondition& a = s.current.armed[i];
    if (a.side == 0) return static_cast<int>(i);
    if (s.current.braking && static_cast<int>(i) == s.current.stop_condition) continue;
    const std::optional<double> t = locateCondition(s, a, 0.0);
    if (t && *t == 0.0) return static_cast<int>(i);
  }
  return -1;
}

std::string conditionDetail(const State& s, const ArmedCondition& a) {
  return s.quiet ? std::string() : a.condition.describe();
}

void beginBrake(State& s) {
  ArmedCondition& armed = s.current.armed[s.current.stop_condition];
  const bool angular = isAngular(armed.condition.variable);
  (void)angular;
  // Uniform deceleration at `acceleration`, a limit that is never exceeded: when the command
  // starts already inside its braking distance the robot comes to rest past the target, and the
  // TERMINATED reply says by how much.
  s.profiler.setTargets(0.0, 0.0);
  s.current.braking = true;
}

// Processes everything that happens at the cursor's instant until nothing more does.
void settleInstant(State& s, int* budget) {
  while ((*budget)-- > 0) {
    if (s.current.id == 0) {
      if (s.fifo.empty()) return;
      startCommand(s, s.fifo.pop());
      continue;
    }
    if (s.current.braking && s.profiler.constantSpeed()) {
      const ArmedCondition& armed = s.current.armed[s.current.stop_condition];
      std::string detail = conditionDetail(s, armed);
      const double miss = conditionValue(s, armed.condition) - armed.condition.value;
      if (!s.quiet && std::abs(miss) > kArmTolerance) {
        detail += " (and stop: at rest " + shortNumber(std::abs(miss)) +
                  (armed.side * miss > 0 ? " past" : " short of") +
                  " the target: the braking distance at acceleration " +
                  shortNumber(s.parameters.acceleration) + " was longer than the way left)";
      }
      finishCurrent(s, Reply::Kind::kTerminated, detail);
      continue;
    }
    const int i = satisfiedNow(s);
    if (i >= 0) {
      finishCurrent(s, Reply::Kind::kTerminated, conditionDetail(s, s.current.armed[i]));
      continue;
    }
    if (s.current.stop_condition >= 0 && !s.current.braking) {
      const std::optional<double> t = locateBrake(s, 0.0);
      if (t && *t == 0.0) {
        beginBrake(s);
        continue;
      }
    }
    return;
  }
}

void emitSignal(State& s, Interval interval, double value) {
  Reply r = makeReply(s, Reply::Kind::kSignal, s.current.id, s.current.command.tag, "");
  r.variable = intervalName(interval);
  r.value = value;
  emit(s, std::move(r));
}

// The next interval-signal instant on the piece (SPEC 4.7), with the threshold crossed.
std::optional<double> locateSignal(const State& s, const IntervalSignal& sig, bool angular,
                                   double h, double* threshold) {
  if (!sig.active) return std::nullopt;
  const WheelSpeedPiece piece = s.profiler.piece();
  const double tread = s.parameters.tread;
  const double vr0 = piece.right.c0, ar = piece.right.c1;
  const double vl0 = piece.left.c0, al = piece.left.c1;
  const Quadratic q = angular
                          ? Quadratic{0.5 * (ar - al) / tread, (vr0 - vl0) / tread, s.cursor.theta}
                          : Quadratic{0.25 * (ar + al), 0.5 * (vr0 + vl0), s.cursor.s};
  std::optional<double> best;
  for (int side : {+1, -1}) {
    const double k = sig.reference + side * sig.interval;
    const std::optional<double> t = firstReach(q, k, side, h);
    if (t && (!best || *t < *best)) {
      best = t;
      *threshold = k;
    }
  }
  return best;
}

// Plans [s.time, s.time + period]: advances the cursor piece by piece, handling every event at
// its instant. Fills s.written with the profile.
void plan(State& s, double period) {
  const double end = s.time + period;
  s.tau = s.time;
  s.cursor = s.pose;
  s.written.clear();
  int budget = kMaxEventsPerTick;
  settleInstant(s, &budget);
  // The status of the tick instant, before later commands of the period latch anything.
  s.status = statusAt(s, s.pose, s.measured_vr, s.measured_vl);
  s.tick_latch = s.latch;
  s.tick_ssi = s.ssi;
  s.tick_ddi = s.ddi;
  while (s.tau < end && budget-- > 0) {
    const double h = std::min(end - s.tau, s.profiler.timeToBreakpoint());
    // The earliest event of each kind on this piece.
    double te = h;
    int condition = -1;
    double t_condition = kInf;
    for (std::size_t i = 0; i < s.current.armed.size(); ++i) {
      if (s.current.braking && static_cast<int>(i) == s.current.stop_condition) continue;
      const std::optional<double> t = locateCondition(s, s.current.armed[i], te);
      if (t && *t < t_condition) {
        t_condition = *t;
        condition = static_cast<int>(i);
        te = std::min(te, *t);
      }
    }
    double threshold_s = 0.0, threshold_d = 0.0;
    const std::optional<double> t_ssi = locateSignal(s, s.ssi, false, te, &threshold_s);
    if (t_ssi) te = std::min(te, *t_ssi);
    const std::optional<double> t_ddi = locateSignal(s, s.ddi, true, te, &threshold_d);
    if (t_ddi) te = std::min(te, *t_ddi);
    std::optional<double> t_brake;
    if (s.current.stop_condition >= 0 && !s.current.braking) {
      t_brake = locateBrake(s, te);
      if (t_brake) te = std::min(te, *t_brake);
    }
    const double piece_start = s.tau;
    const bool at_end = s.tau + te >= end - kSameInstant * period;
    if (at_end) {
      advance(s, end - s.tau);
      s.tau = end;
    } else {
      advance(s, te);
    }
    // Handle what was located at this instant, trusting the locator (re-testing the condition
    // at the new state could disagree by rounding and stall). Signals first: an instant may
    // carry both a signal and a termination.
    const double now = s.tau - piece_start;
    auto here = [&](const std::optional<double>& t) {
      return t && *t <= now + kSameInstant * period;
    };
    if (here(t_ssi)) {
      s.ssi.reference = threshold_s;  // the exact threshold, so signals do not drift
      emitSignal(s, Interval::kSSI, s.cursor.s);
    }
    if (here(t_ddi)) {
      s.ddi.reference = threshold_d;
      emitSignal(s, Interval::kDDI, s.cursor.theta);
    }
    if (condition >= 0 && here(t_condition)) {
      finishCurrent(s, Reply::Kind::kTerminated, conditionDetail(s, s.current.armed[condition]));
    } else if (here(t_brake)) {
      beginBrake(s);
    }
    settleInstant(s, &budget);
  }
}

void releasePending(State& s, double upto) {
  std::size_t kept = 0;
  for (std::size_t i = 0; i < s.pending.size(); ++i) {
    Pending& p = s.pending[i];
    if (p.reply.time <= upto) {
      if (p.reply.kind == Reply::Kind::kStarted) {
        s.executing_id = p.reply.command_id;
        s.executing_tag = p.reply.tag;
      } else if (p.reply.command_id == s.executing_id &&
                 (p.reply.kind == Reply::Kind::kTerminated ||
                  p.reply.kind == Reply::Kind::kAborted)) {
        s.executing_id = 0;
      }
      if (p.has_sample) s.samples.push_back(p.sample);
      if (!s.quiet) s.replies.push_back(std::move(p.reply));
    } else {
      if (kept != i) s.pending[kept] = std::move(p);  // never self-move: it empties strings
      ++kept;
    }
  }
  s.pending.resize(kept);
}

void refreshStatus(State& s) {
  const uint32_t id = s.status.command_id;
  const uint32_t queued = s.status.queued;
  s.status = statusAt(s, s.pose, s.measured_vr, s.measured_vl);
  s.status.command_id = id;
  s.status.queued = queued;
}

Reply controlReply(const State& s, const std::string& variable, double value,
                   const std::string& detail) {
  Reply r;
  r.kind = Reply::Kind::kValue;
  r.variable = variable;
  r.value = value;
  r.detail = detail;
  r.time = s.time;
  r.status = s.status;
  return r;
}

// set, reset, terminate and cancel, at the start of a tick (before planning).
void applyDeferred(State& s) {
  std::vector<Deferred> deferred;
  deferred.swap(s.deferred);
  s.tau = s.time;
  s.cursor = s.pose;
  for (const Deferred& d : deferred) {
    // Each reply carries the status of its instant, after what the previous commands did.
    s.status = statusAt(s, s.pose, s.measured_vr, s.measured_vl);
    const ControlCommand& c = d.command;
    switch (c.kind) {
      case ControlCommand::Kind::kSet: {
        IntervalSignal& sig = c.interval == Interval::kSSI ? s.ssi : s.ddi;
        sig.active = true;
        sig.interval = c.value;
        sig.reference = c.interval == Interval::kSSI ? s.pose.s : s.pose.theta;
        s.replies.push_back(controlReply(s, intervalName(c.interval), c.value, "set"));
        break;
      }
      case ControlCommand::Kind::kReset: {
        IntervalSignal& sig = c.interval == Interval::kSSI ? s.ssi : s.ddi;
        sig.active = false;
        s.replies.push_back(controlReply(s, intervalName(c.interval), 0.0, "reset"));
        break;
      }
      case ControlCommand::Kind::kTerminate: {
        Reply ack;
        ack.kind = Reply::Kind::kAccepted;
        ack.detail = s.current.id != 0 ? "terminate" : "terminate: no motion command executing";
        ack.time = s.time;
        ack.status = s.status;
        s.replies.push_back(ack);
        if (s.current.id != 0) {
          finishCurrent(s, Reply::Kind::kTerminated, "terminate");
          releasePending(s, s.time);
        }
        break;
      }
      case ControlCommand::Kind::kCancel: {
        Reply ack;
        ack.kind = Reply::Kind::kAccepted;
        ack.detail = "cancel";
        ack.time = s.time;
        ack.status = s.status;
        s.replies.push_back(ack);
        for (QueuedCommand& q : s.fifo.removeBefore(d.next_id)) {
          Reply r;
          r.kind = Reply::Kind::kCancelled;
          r.command_id = q.id;
          r.tag = q.command.tag;
          r.detail = "cancel";
          r.time = s.time;
          r.status = s.status;
          s.replies.push_back(r);
        }
        break;
      }
      default:
        break;
    }
  }
}

}  // namespace

// ------------------------------------------------------------------------------------------------

LegEngine::LegEngine(const LegParameters& parameters, WheelInterface* driver) : driver_(driver) {
  const std::string problem = parameters.validate();
  if (!problem.empty()) throw std::invalid_argument("yamabico_leg parameters: " + problem);
  if (driver == nullptr) throw std::invalid_argument("yamabico_leg: no wheel driver");
  state_ = std::make_unique<State>(parameters);
  state_->profiler.reset(0.0, 0.0);
}

LegEngine::~LegEngine() = default;

const LegVariables& LegEngine::status() const { return state_->status; }
double LegEngine::time() const { return state_->time; }
const LegParameters& LegEngine::parameters() const { return state_->parameters; }

bool LegEngine::busy() const {
  const State& s = *state_;
  return s.current.id != 0 || !s.fifo.empty() || !s.pending.empty() || !s.deferred.empty();
}

bool LegEngine::atRest() const {
  const State& s = *state_;
  return s.profiler.right() == 0.0 && s.profiler.left() == 0.0 && s.profiler.constantSpeed() &&
         std::abs(s.measured_vr) <= 1e-9 && std::abs(s.measured_vl) <= 1e-9;
}

std::vector<Reply> LegEngine::takeReplies() {
  std::vector<Reply> out;
  out.swap(state_->replies);
  return out;
}

std::vector<PathSample> LegEngine::takePathSamples() {
  std::vector<PathSample> out;
  out.swap(state_->samples);
  return out;
}

ExecuteResult LegEngine::execute(std::string_view text) {
  State& s = *state_;
  ExecuteResult result;
  ParseResult parsed = parseCommandSequence(text);
  auto reject = [&](const std::string& message) {
    result.success = false;
    result.message = message;
    Reply r;
    r.kind = Reply::Kind::kError;
    r.detail = message;
    r.time = s.time;
    r.status = s.status;
    s.replies.push_back(r);
    return result;
  };
  if (!parsed.ok()) return reject(parsed.error->message());
  // FIFO room (SPEC 3.1): a sequence that would overflow is rejected whole.
  std::size_t room = s.fifo.room(s.current.id != 0);
  for (const ParsedCommand& pc : parsed.commands) {
    if (!std::holds_alternative<MotionCommand>(pc.command)) continue;
    if (room == 0) {
      char where[96];
      std::snprintf(where, sizeof(where), "%d:%d: ", pc.location.line, pc.location.column);
      return reject(std::string(where) + "the FIFO is full (fifo_capacity " +
                    std::to_string(s.parameters.fifo_capacity) + "): the sequence is rejected");
    }
    --room;
  }
  result.success = true;
  for (const ParsedCommand& pc : parsed.commands) {
    ExecuteResult one = std::holds_alternative<MotionCommand>(pc.command)
                            ? execute(std::get<MotionCommand>(pc.command))
                            : execute(std::get<ControlCommand>(pc.command));
    result.ids.insert(result.ids.end(), one.ids.begin(), one.ids.end());
    result.values.insert(result.values.end(), one.values.begin(), one.values.end());
  }
  return result;
}

ExecuteResult LegEngine::execute(const MotionCommand& command) {
  State& s = *state_;
  ExecuteResult result;
  auto reject = [&](const std::string& message) {
    result.message = message;
    Reply r;
    r.kind = Reply::Kind::kError;
    r.tag = command.tag;
    r.detail = message;
    r.time = s.time;
    r.status = s.status;
    s.replies.push_back(r);
    return result;
  };
  if (const auto problem = validateMotionCommand(command)) return reject(*problem);
  if (s.fifo.room(s.current.id != 0) == 0) {
    return reject("the FIFO is full (fifo_capacity " + std::to_string(s.parameters.fifo_capacity) +
                  ")");
  }
  const uint32_t id = s.next_id++;
  s.fifo.push(QueuedCommand{id, command});
  s.status.queued = static_cast<uint32_t>(s.fifo.waiting());
  Reply r;
  r.kind = Reply::Kind::kAccepted;
  r.command_id = id;
  r.tag = command.tag;
  r.detail = command.describe();
  r.time = s.time;
  r.status = s.status;
  s.replies.push_back(r);
  result.success = true;
  result.ids.push_back(id);
  return result;
}

ExecuteResult LegEngine::execute(const ControlCommand& command) {
  State& s = *state_;
  ExecuteResult result;
  if (const auto problem = validateControlCommand(command)) {
    result.message = *problem;
    Reply r;
    r.kind = Reply::Kind::kError;
    r.detail = *problem;
    r.time = s.time;
    r.status = s.status;
    s.replies.push_back(r);
    return result;
  }
  result.success = true;
  switch (command.kind) {
    case ControlCommand::Kind::kGet: {
      const double value = s.status.value(command.variable);
      result.values.push_back(value);
      s.replies.push_back(controlReply(s, variableName(command.variable), value, "get"));
      break;
    }
    case ControlCommand::Kind::kUpdate: {
      // A coordinate correction, not motion (SPEC 2): the latched reference moves with the value
      // so the offset does not jump; so do the interval references and planned event statuses.
      const double delta = command.value - s.status.value(command.variable);
      auto shift = [&](LegVariables& st) {
        switch (command.variable) {
          case Variable::kXX:
            st.xx += delta;
            break;
          case Variable::kYY:
            st.yy += delta;
            break;
          case Variable::kDD:
            st.dd += delta;
            break;
          case Variable::kSS:
            st.ss += delta;
            break;
          default:
            break;
        }
      };
      // The value itself is written (not old + delta, which rounds).
      switch (command.variable) {
        case Variable::kXX:
          s.pose.x = command.value;
          s.latch.x0 += delta;
          break;
        case Variable::kYY:
          s.pose.y = command.value;
          s.latch.y0 += delta;
          break;
        case Variable::kDD:
          s.pose.theta = command.value;
          s.latch.d0 += delta;
          s.ddi.reference += delta;
          break;
        case Variable::kSS:
          s.pose.s = command.value;
          s.latch.s0 += delta;
          s.ssi.reference += delta;
          break;
        default:
          break;
      }
      shift(s.status);
      switch (command.variable) {
        case Variable::kXX:
          s.status.xx = command.value;
          break;
        case Variable::kYY:
          s.status.yy = command.value;
          break;
        case Variable::kDD:
          s.status.dd = command.value;
          break;
        case Variable::kSS:
          s.status.ss = command.value;
          break;
        default:
          break;
      }
      for (Pending& p : s.pending) {
        shift(p.reply.status);
        if (p.reply.kind == Reply::Kind::kSignal &&
            ((command.variable == Variable::kSS && p.reply.variable == "SSI") ||
             (command.variable == Variable::kDD && p.reply.variable == "DDI"))) {
          p.reply.value += delta;
        }
      }
      switch (command.variable) {
        case Variable::kXX:
          s.tick_latch.x0 += delta;
          break;
        case Variable::kYY:
          s.tick_latch.y0 += delta;
          break;
        case Variable::kDD:
          s.tick_latch.d0 += delta;
          s.tick_ddi.reference += delta;
          break;
        case Variable::kSS:
          s.tick_latch.s0 += delta;
          s.tick_ssi.reference += delta;
          break;
        default:
          break;
      }
      s.replies.push_back(controlReply(s, variableName(command.variable), command.value, "update"));
      break;
    }
    default:
      s.deferred.push_back(Deferred{command, s.next_id});
      break;
  }
  return result;
}

void LegEngine::tick(double time) {
  State& s = *state_;
  std::string error;
  WheelReading reading;
  if (!driver_->read(time, &reading, &error)) {
    s.time = std::max(s.time, time);
    abort("driver read failed: " + error);
    return;
  }
  const double r = s.parameters.wheel_radius;
  if (!s.started) {
    s.started = true;
    s.odometry.reset(reading);
  } else {
    if (time <= s.time) return;
    s.pose = s.odometry.integrate(s.pose, reading, s.written);
  }
  s.time = time;
  s.measured_vr = reading.right_velocity * r;
  s.measured_vl = reading.left_velocity * r;
  releasePending(s, time + kSameInstant);

  // Status at the tick, before planning latches anything for commands that start later in it.
  s.status.command_id = s.current.id;
  s.status.queued = static_cast<uint32_t>(s.fifo.waiting());
  refreshStatus(s);
  applyDeferred(s);

  plan(s, s.parameters.controlPeriod());
  releasePending(s, time + kSameInstant);
  PathSample sample{time,
                    s.pose.x,
                    s.pose.y,
                    s.pose.theta,
                    s.measured_vr,
                    s.measured_vl,
                    s.status.command_id,
                    !s.status.cns,
                    false};
  s.samples.push_back(sample);

  WheelCommand& command = s.command_out;
  command.right_velocity = s.profiler.right() / r;
  command.left_velocity = s.profiler.left() / r;
  command.profile = s.written;
  if (!driver_->write(command, &error)) abort("driver write failed: " + error);
}

void LegEngine::abort(const std::string& reason) {
  State& s = *state_;
  // What was planned after the last tick has not happened: those replies are dropped, the
  // command executing at the tick is ABORTED, and the commands that had only been planned to
  // start since never started, so they are CANCELLED with the waiting ones.
  releasePending(s, s.time + kSameInstant);
  std::vector<std::pair<uint32_t, std::string>> never_started;
  for (const Pending& p : s.pending) {
    if (p.reply.kind == Reply::Kind::kStarted && p.reply.command_id != s.executing_id) {
      never_started.emplace_back(p.reply.command_id, p.reply.tag);
    }
  }
  if (!s.pending.empty()) {
    s.latch = s.tick_latch;
    s.ssi.reference = s.tick_ssi.reference;
    s.ddi.reference = s.tick_ddi.reference;
  }
  s.pending.clear();
  s.tau = s.time;
  s.cursor = s.pose;
  refreshStatus(s);
  s.status.command_id = s.executing_id;
  auto reply = [&](Reply::Kind kind, uint32_t id, const std::string& tag,
                   const std::string& detail) {
    Reply r;
    r.kind = kind;
    r.command_id = id;
    r.tag = tag;
    r.detail = detail;
    r.time = s.time;
    r.status = s.status;
    s.replies.push_back(r);
  };
  if (s.executing_id != 0) {
    reply(Reply::Kind::kAborted, s.executing_id, s.executing_tag, reason);
  }
  s.status.command_id = 0;  // the CANCELLED replies come after the abort
  for (const auto& [id, tag] : never_started) {
    reply(Reply::Kind::kCancelled, id, tag, "cancelled by abort: " + reason);
  }
  while (!s.fifo.empty()) {
    QueuedCommand q = s.fifo.pop();
    reply(Reply::Kind::kCancelled, q.id, q.command.tag, "cancelled by abort: " + reason);
  }
  s.current = Executing{};
  s.executing_id = 0;
  s.profiler.reset(0.0, 0.0);
  s.written.clear();
  s.status.command_id = 0;
  s.status.queued = 0;
  WheelCommand stop;  // zero set-points, no profile
  std::string error;
  driver_->write(stop, &error);
}

std::vector<PathSample> LegEngine::predictPath(double horizon, double step) const {
  // A copy of the engine's state on an ideal simulator, planned with period `step` (events are
  // located exactly inside any period, so a long one loses nothing).
  std::vector<PathSample> out;
  const State& src = *state_;
  if (!src.started) return out;
  IdealEncoders simulator(src.time, src.measured_vl / src.parameters.wheel_radius,
                          src.measured_vr / src.parameters.wheel_radius);
  LegParameters p = src.parameters;
  p.control_rate = 1.0 / step;
  LegEngine copy(p, &simulator);
  *copy.state_ = src;
  State& s = *copy.state_;
  s.parameters = p;
  s.replies.clear();
  s.samples.clear();
  s.quiet = true;
  WheelCommand command;
  command.profile = src.written;
  if (!src.written.empty()) {
    command.right_velocity = src.written.back().rightVelocityAt(src.written.back().end());
    command.left_velocity = src.written.back().leftVelocityAt(src.written.back().end());
  }
  std::string error;
  simulator.write(command, &error);
  WheelReading start;  // field by field: the order of WheelReading's members is easy to mix up
  start.time = src.time;
  start.left_velocity = src.measured_vl / p.wheel_radius;
  start.right_velocity = src.measured_vr / p.wheel_radius;
  s.odometry.reset(start);
  // The current period was planned with the real period: its end is the copy's first tick.
  double t = src.time + src.parameters.controlPeriod();
  out.push_back(PathSample{src.time, src.pose.x, src.pose.y, src.pose.theta, src.measured_vr,
                           src.measured_vl, src.status.command_id, !src.status.cns, false});
  while (t <= src.time + horizon) {
    copy.tick(t);
    for (const PathSample& sample : copy.takePathSamples()) out.push_back(sample);
    if (!copy.busy() && copy.atRest()) break;
    t += step;
  }
  return out;
}

}  // namespace core
}  // namespace yamabico_leg
