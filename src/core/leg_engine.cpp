// The leg engine (paper section 2.2) as a facade over its units (include/yamabico_leg/core/engine):
// the period planner, the condition model, the executing motion, the reply log, the control
// commands and the interval signals. A tick reads the encoders, integrates odometry, releases
// the replies of events that have happened, applies deferred control commands and plans the
// coming period.
#include "yamabico_leg/core/leg_engine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "yamabico_leg/core/command_parser.h"
#include "yamabico_leg/core/engine/engine_units.h"
#include "yamabico_leg/core/engine/period_planner.h"
#include "yamabico_leg/core/ideal_encoders.h"
#include "yamabico_leg/core/run_to_rest.h"
#include "yamabico_leg/core/runtime_settings.h"

namespace yamabico_leg {
namespace core {

using engine::ControlCommands;
using engine::EngineUnits;
using engine::PeriodPlanner;

namespace {

constexpr double kSameInstant = PeriodPlanner::kSameInstant;
// The one message of a motion command refused while locked (doc/contract.md 7.2).
constexpr const char* kEmergencyStopEngaged = "emergency stop engaged";
// The one message of an update of XX YY DD refused under world_from_tf (doc/frames.md "Frames").
constexpr const char* kWorldOwnedByLocalizer =
    "the world frame is owned by the localizer (world_from_tf): XX YY DD follow its transform, "
    "update refused";

bool movesWorld(const ControlCommand& command) {
  return command.kind == ControlCommand::Kind::kUpdate && command.variable != Variable::kSS;
}

PathSample measuredSample(const EngineUnits& u) {
  return PathSample{u.measured.time,
                    u.measured.pose.x,
                    u.measured.pose.y,
                    u.base.dd(u.measured.pose.theta),
                    u.measured.vr,
                    u.measured.vl,
                    u.status.command_id,
                    !u.status.cns,
                    false};
}

}  // namespace

LegEngine::LegEngine(const LegParameters& parameters, WheelInterface* driver) : driver_(driver) {
  const std::string problem = parameters.validate();
  if (!problem.empty()) throw std::invalid_argument("yamabico_leg parameters: " + problem);
  if (driver == nullptr) throw std::invalid_argument("yamabico_leg: no wheel driver");
  units_ = std::make_unique<EngineUnits>(parameters);
}

LegEngine::~LegEngine() = default;

const LegVariables& LegEngine::status() const { return units_->status; }
double LegEngine::time() const { return units_->measured.time; }
const LegParameters& LegEngine::parameters() const { return units_->parameters; }

bool LegEngine::busy() const {
  const EngineUnits& u = *units_;
  return u.motion.executing() || !u.fifo.empty() || u.log.hasPending() || !u.controls.empty();
}

bool LegEngine::atRest() const {
  const EngineUnits& u = *units_;
  return u.profiler.right() == 0.0 && u.profiler.left() == 0.0 && u.profiler.constantSpeed() &&
         std::abs(u.measured.vr) <= 1e-9 && std::abs(u.measured.vl) <= 1e-9;
}

std::vector<Reply> LegEngine::takeReplies() { return units_->log.takeReplies(); }
std::vector<PathSample> LegEngine::takePathSamples() { return units_->log.takeSamples(); }

ExecuteResult LegEngine::execute(std::string_view text) {
  EngineUnits& u = *units_;
  ExecuteResult result;
  ParseResult parsed = parseCommandSequence(text);
  auto reject = [&](const std::string& message) {
    result.success = false;
    result.message = message;
    u.log.post(makeReply(Reply::Kind::kError, u.measured.time, u.status, 0, {}, message));
    return result;
  };
  if (!parsed.ok()) return reject(parsed.error->message());
  // The lock is not about the text: its message names no line:column (doc/language.md "Errors").
  if (u.safety.locked()) {
    for (const ParsedCommand& pc : parsed.commands) {
      if (std::holds_alternative<MotionCommand>(pc.command)) return reject(kEmergencyStopEngaged);
    }
  }
  // FIFO room (doc/contract.md 4.1): a sequence that would overflow is rejected whole, and so is
  // one with an interval too small for the control rate (doc/semantics.md, "Interval signals").
  std::size_t room = u.fifo.room(u.motion.executing());
  for (const ParsedCommand& pc : parsed.commands) {
    if (const auto* control = std::get_if<ControlCommand>(&pc.command)) {
      std::optional<std::string> problem =
          control->kind == ControlCommand::Kind::kSet
              ? engine::checkSignalInterval(control->interval, control->value, u.parameters)
              : std::nullopt;
      if (movesWorld(*control) && u.world.ownedByLocalizer()) problem = kWorldOwnedByLocalizer;
      if (problem) {
        char where[96];
        std::snprintf(where, sizeof(where), "%d:%d: ", pc.location.line, pc.location.column);
        return reject(std::string(where) + *problem);
      }
      continue;
    }
    if (room == 0) {
      char where[96];
      std::snprintf(where, sizeof(where), "%d:%d: ", pc.location.line, pc.location.column);
      return reject(std::string(where) + "the FIFO is full (fifo_capacity " +
                    std::to_string(u.parameters.fifo_capacity) + "): the sequence is rejected");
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
  EngineUnits& u = *units_;
  ExecuteResult result;
  auto reject = [&](const std::string& message) {
    result.message = message;
    u.log.post(makeReply(Reply::Kind::kError, u.measured.time, u.status, 0, command.tag, message));
    return result;
  };
  if (u.safety.locked()) return reject(kEmergencyStopEngaged);
  if (const auto problem = validateMotionCommand(command)) return reject(*problem);
  if (u.fifo.room(u.motion.executing()) == 0) {
    return reject("the FIFO is full (fifo_capacity " + std::to_string(u.parameters.fifo_capacity) +
                  ")");
  }
  const uint32_t id = u.next_id++;
  u.fifo.push(QueuedCommand{id, command});
  u.status.queued = static_cast<uint32_t>(u.fifo.waiting());
  Reply accepted = makeReply(Reply::Kind::kAccepted, u.measured.time, u.status, id, command.tag,
                             command.describe());
  accepted.command = command;
  u.log.post(std::move(accepted));
  result.success = true;
  result.ids.push_back(id);
  // A motion command ends velocity mode; it starts at the next tick (doc/contract.md 7.1). A
  // cmd_vel timeout planned after the request's instant (velocity mode already ended at the
  // period's end) does not happen.
  u.safety.endVelocity();
  undoTimeout(engine::Timeout::kCmdVel, request_time_);
  return result;
}

ExecuteResult LegEngine::execute(const std::vector<MotionCommand>& commands) {
  EngineUnits& u = *units_;
  ExecuteResult result;
  auto reject = [&](const std::string& tag, const std::string& message) {
    result.message = message;
    u.log.post(makeReply(Reply::Kind::kError, u.measured.time, u.status, 0, tag, message));
    return result;
  };
  if (u.safety.locked() && !commands.empty()) return reject(commands[0].tag, kEmergencyStopEngaged);
  for (std::size_t i = 0; i < commands.size(); ++i) {
    const std::string where = "commands[" + std::to_string(i) + "]: ";
    if (const auto problem = validateMotionCommand(commands[i])) {
      return reject(commands[i].tag, where + *problem);
    }
  }
  if (commands.size() > u.fifo.room(u.motion.executing())) {
    return reject({},
                  "the FIFO is full (fifo_capacity " + std::to_string(u.parameters.fifo_capacity) +
                      "): " + std::to_string(commands.size()) + " commands do not fit; rejected");
  }
  result.success = true;
  for (const MotionCommand& command : commands) {
    const ExecuteResult one = execute(command);
    result.ids.insert(result.ids.end(), one.ids.begin(), one.ids.end());
  }
  return result;
}

void LegEngine::cancelCommands(const std::vector<uint32_t>& ids, const std::string& detail) {
  units_->controls.deferCancelIds(std::set<uint32_t>(ids.begin(), ids.end()), detail);
}

std::optional<std::string> LegEngine::checkControl(const ControlCommand& command) const {
  if (auto problem = validateControlCommand(command)) return problem;
  if (command.kind == ControlCommand::Kind::kSet) {
    return engine::checkSignalInterval(command.interval, command.value, units_->parameters);
  }
  if (movesWorld(command) && units_->world.ownedByLocalizer()) {
    return std::string(kWorldOwnedByLocalizer);
  }
  return std::nullopt;
}

Pose2 LegEngine::worldFromOdom() const { return units_->world.worldFromOdom(); }

ExecuteResult LegEngine::updatePose(const Pose2& pose) {
  EngineUnits& u = *units_;
  ExecuteResult result;
  const std::pair<Variable, double> updates[] = {
      {Variable::kXX, pose.x}, {Variable::kYY, pose.y}, {Variable::kDD, pose.theta}};
  // All three checked as `update`s are (finite, in range, the world not the localizer's) before
  // any is applied.
  for (const auto& [variable, value] : updates) {
    ControlCommand update;
    update.kind = ControlCommand::Kind::kUpdate;
    update.variable = variable;
    update.value = value;
    if (const auto problem = checkControl(update)) {
      result.message = *problem;
      u.log.post(makeReply(Reply::Kind::kError, u.measured.time, u.status, 0, {}, *problem));
      return result;
    }
  }
  for (const auto& [variable, value] : updates) ControlCommands::update(u, variable, value);
  result.success = true;
  return result;
}

void LegEngine::followWorld(const Pose2& world_from_odom) {
  ControlCommands::followWorld(*units_, world_from_odom);
}

void LegEngine::setWorldOwnedByLocalizer(bool owned) { units_->world.setOwnedByLocalizer(owned); }

ExecuteResult LegEngine::execute(const ControlCommand& command) {
  EngineUnits& u = *units_;
  ExecuteResult result;
  if (const auto problem = checkControl(command)) {
    result.message = *problem;
    u.log.post(makeReply(Reply::Kind::kError, u.measured.time, u.status, 0, {}, *problem));
    return result;
  }
  result.success = true;
  switch (command.kind) {
    case ControlCommand::Kind::kGet:
      result.values.push_back(ControlCommands::get(u, command.variable));
      break;
    case ControlCommand::Kind::kUpdate:
      ControlCommands::update(u, command.variable, command.value);
      break;
    default:
      u.controls.defer(command, u.next_id);
      break;
  }
  return result;
}

ExecuteResult LegEngine::reconfigure(const LegParameters& next) {
  const LegParameters& now = units_->parameters;
  ExecuteResult result;
  const char* fixed = next.tread != now.tread                 ? "tread"
                      : next.wheel_radius != now.wheel_radius ? "wheel_radius"
                      : next.left_wheel_radius_multiplier != now.left_wheel_radius_multiplier
                          ? "left_wheel_radius_multiplier"
                      : next.right_wheel_radius_multiplier != now.right_wheel_radius_multiplier
                          ? "right_wheel_radius_multiplier"
                      : next.tread_multiplier != now.tread_multiplier ? "tread_multiplier"
                      : next.control_rate != now.control_rate         ? "control_rate"
                      : next.fifo_capacity != now.fifo_capacity       ? "fifo_capacity"
                                                                      : nullptr;
  if (fixed != nullptr) {
    result.message = std::string(fixed) + " cannot change at run time";
    return result;
  }
  result.message = next.validate();
  if (!result.message.empty()) return result;
  staged_ = next;
  result.success = true;
  return result;
}

void LegEngine::applyStaged() {
  if (!staged_) return;
  EngineUnits& u = *units_;
  LegParameters& p = u.parameters;
#define YAMABICO_LEG_APPLY(name) p.name = staged_->name;
  YAMABICO_LEG_ENGINE_SETTINGS(YAMABICO_LEG_APPLY)
#undef YAMABICO_LEG_APPLY
  // The condition model is built from u.parameters for every piece, so it and the profiler
  // change at the same instant.
  u.profiler.setDefaults(p.acceleration, p.transient);
  staged_.reset();
}

void LegEngine::setOdometryModel(const OdometryModel& model) {
  EngineUnits& u = *units_;
  u.odometry_step = engine::OdometryStep(u.parameters.geometry(), model);
}

bool LegEngine::addGyroSample(double time, double rate, double rate_variance) {
  return units_->odometry_step.addGyroSample(time, rate, rate_variance, units_->measured.time);
}

const OdometryCovariance& LegEngine::odometryCovariance() const {
  return units_->odometry_step.covariance();
}

bool LegEngine::gyroInUse() const { return units_->odometry_step.gyroInUse(); }

void LegEngine::tick(double time) {
  EngineUnits& u = *units_;
  std::string error;
  WheelReading reading;
  if (!driver_->read(time, &reading, &error)) {
    u.measured.time = std::max(u.measured.time, time);
    abort("driver read failed: " + error);
    return;
  }
  const WheelGeometry g = u.parameters.geometry();
  if (!u.measured.started) {
    u.measured.started = true;
    u.odometry.reset(reading);
  } else {
    if (time <= u.measured.time) return;
    const WheelReading last = u.odometry.lastReading();
    const PathState wheels = u.odometry.integrate(u.measured.pose, reading, u.written);
    u.measured.pose = u.odometry_step.advance(u.measured.pose, wheels, last, reading);
    ControlCommands::rebase(u);
  }
  u.measured.time = time;
  u.measured.vr = g.rightSurface(reading.right_velocity);
  u.measured.vl = g.leftSurface(reading.left_velocity);
  u.log.release(time + kSameInstant);
  applyStaged();

  // Status at the tick, before planning latches anything for commands that start later in it.
  u.status = u.measuredStatus();
  ControlCommands::applyDeferred(u);

  request_time_ = time;
  PeriodPlanner(u).plan(u.parameters.controlPeriod());
  u.log.release(time + kSameInstant);
  u.log.record(measuredSample(u));
  writeProfile();
}

void LegEngine::writeProfile() {
  EngineUnits& u = *units_;
  const WheelGeometry g = u.parameters.geometry();
  command_out_.right_velocity = g.rightJoint(u.profiler.right());
  command_out_.left_velocity = g.leftJoint(u.profiler.left());
  command_out_.profile = u.written;
  std::string error;
  if (!driver_->write(command_out_, &error)) abort("driver write failed: " + error);
}

// ---------------------------------------------------------------------------------------------
// Velocity mode and stops (doc/contract.md 7.1, 7.2; doc/architecture.md "Velocity mode and
// stops"): each acts at the instant its request is taken, inside the period planned at the last
// tick, and the rest of that period is planned again from there.

double LegEngine::requestTime(double time) const {
  const EngineUnits& u = *units_;
  if (!u.measured.started) return u.measured.time;
  const double end = u.measured.time + u.parameters.controlPeriod();
  return std::min(std::max(time, u.measured.time), end);
}

LegVariables LegEngine::rewoundStatus(const engine::Rollback& back) const {
  const EngineUnits& u = *units_;
  LegVariables status = u.statusAt(back.pose, u.profiler.right(), u.profiler.left());
  status.queued = static_cast<uint32_t>(back.never_started.size() + u.fifo.waiting());
  return status;
}

void LegEngine::endAll(const engine::Ending& ending, double time, LegVariables status,
                       const std::vector<std::pair<uint32_t, std::string>>& never_started,
                       ExecuteResult* result) {
  EngineUnits& u = *units_;
  // What the client has heard of is what ends: the command whose STARTED was released.
  status.command_id = u.log.announcedId();
  u.endAll(ending, u.log.announcedId(), u.log.announcedTag(), never_started,
           [&](Reply::Kind kind, uint32_t id, const std::string& tag, const std::string& detail) {
             u.log.post(makeReply(kind, time, status, id, tag, detail));
             status.command_id = 0;  // the CANCELLED replies come after the executing one's
             if (result) result->ids.push_back(id);
           });
  u.log.clearAnnounced();
}

void LegEngine::replanFrom(double time, const PathState& pose) {
  EngineUnits& u = *units_;
  if (u.measured.started) {
    PeriodPlanner(u, time, pose).planToPeriodEnd(u.parameters.controlPeriod());
  }
  u.log.release(time + kSameInstant);
  if (u.measured.started) writeProfile();
}

void LegEngine::undoTimeout(engine::Timeout kind, double time) {
  const std::optional<engine::Rollback> back = units_->rollbackTo(time, kind);
  if (back) replanFrom(back->time, back->pose);
}

void LegEngine::activity(double time) {
  EngineUnits& u = *units_;
  const double t = requestTime(time);
  request_time_ = t;
  u.safety.activity(time);
  undoTimeout(engine::Timeout::kBrain, t);
}

TwistResult LegEngine::velocity(const Twist& twist, double time) {
  EngineUnits& u = *units_;
  activity(time);
  const double t = request_time_;
  TwistResult result;
  result.ignored_fields = engine::ignoredTwistFields(twist);
  if (const std::optional<std::string> field = engine::nonFiniteTwistField(twist)) {
    result.outcome = TwistResult::Outcome::kRejected;
    result.message = "cmd_vel: " + *field + " is not finite (" +
                     formatNumber(*field == "linear.x"    ? twist.linear[0]
                                  : *field == "linear.y"  ? twist.linear[1]
                                  : *field == "linear.z"  ? twist.linear[2]
                                  : *field == "angular.x" ? twist.angular[0]
                                  : *field == "angular.y" ? twist.angular[1]
                                                          : twist.angular[2]) +
                     "): the Twist is ignored";
    u.log.post(makeReply(Reply::Kind::kError, t, u.status, 0, {}, result.message));
    return result;
  }
  if (u.safety.locked()) {
    result.outcome = TwistResult::Outcome::kIgnoredLocked;
    result.message = "cmd_vel ignored: " + std::string(kEmergencyStopEngaged);
    return result;
  }
  u.log.release(t + kSameInstant);
  const bool sequence = u.log.announcedId() != 0 || u.motion.executing() || !u.fifo.empty();
  if (sequence && !u.parameters.cmd_vel_preempts) {
    result.outcome = TwistResult::Outcome::kIgnoredBusy;
    result.message = "cmd_vel ignored: a motion command executes or waits (cmd_vel_preempts false)";
    return result;
  }
  const engine::Rollback back = *u.rollbackTo(t);
  if (sequence) {
    endAll(engine::Ending{Reply::Kind::kTerminated, "cmd_vel", "cmd_vel", engine::Halt::kNone}, t,
           rewoundStatus(back), back.never_started, nullptr);
    result.outcome = TwistResult::Outcome::kPreempted;
  }
  const WheelTargets targets =
      engine::velocityTargets(twist.linear[0], twist.angular[2], u.parameters);
  result.limited = targets.limited;
  u.safety.twist(t);
  u.profiler.setTargets(targets.right, targets.left);
  replanFrom(t, back.pose);
  return result;
}

ExecuteResult LegEngine::stop(double time, const std::string& detail) {
  EngineUnits& u = *units_;
  activity(time);
  const double t = request_time_;
  ExecuteResult result;
  result.success = true;
  const engine::Rollback back = *u.rollbackTo(t);
  endAll(engine::Ending{Reply::Kind::kAborted, detail, detail, engine::Halt::kBrake}, t,
         rewoundStatus(back), back.never_started, &result);
  replanFrom(t, back.pose);
  result.message = result.ids.empty() ? "stopping: no motion command was executing or waiting"
                                      : "stopping: " + std::to_string(result.ids.size()) +
                                            " motion command(s) ended";
  return result;
}

void LegEngine::emergencyStop(bool engaged, double time) {
  EngineUnits& u = *units_;
  if (engaged == u.safety.locked()) {
    activity(time);
    return;
  }
  if (engaged) {
    stop(time, "emergency_stop");
    u.safety.setLocked(true);
  } else {
    activity(time);
    u.safety.setLocked(false);
  }
  u.status.mode = u.safety.mode(u.motion.executing() || !u.fifo.empty(), u.profiler);
  u.status.emergency_stop = u.safety.locked();
}

bool LegEngine::locked() const { return units_->safety.locked(); }

LegMode LegEngine::mode() const {
  const EngineUnits& u = *units_;
  return u.safety.mode(u.motion.executing() || !u.fifo.empty() || u.log.announcedId() != 0,
                       u.profiler);
}

std::vector<EngineNotice> LegEngine::takeNotices() { return units_->log.takeNotices(); }

void LegEngine::abort(const std::string& reason) {
  EngineUnits& u = *units_;
  // What was planned after the last tick has not happened: those replies are dropped, the
  // command executing at the tick is ABORTED, and the commands that had only been planned to
  // start since never started, so they are CANCELLED with the waiting ones.
  const engine::Rollback back = *u.rollbackTo(u.measured.time);
  LegVariables status = u.measuredStatus();
  status.queued = u.status.queued;
  endAll(engine::Ending{Reply::Kind::kAborted, reason, "cancelled by abort: " + reason,
                        engine::Halt::kStep},
         u.measured.time, status, back.never_started, nullptr);
  u.status = status;
  u.status.command_id = 0;
  u.status.queued = 0;
  WheelCommand stop;  // zero set-points, no profile
  std::string error;
  driver_->write(stop, &error);
}

std::vector<PathSample> LegEngine::predictPath(double horizon, double step) const {
  // A copy of the engine's units on an ideal simulator, planned with period `step` (events are
  // located exactly inside any period, so a long one loses nothing).
  std::vector<PathSample> out;
  const EngineUnits& src = *units_;
  if (!src.measured.started) return out;
  const WheelGeometry g = src.parameters.geometry();
  IdealEncoders simulator(src.measured.time, g.leftJoint(src.measured.vl),
                          g.rightJoint(src.measured.vr));
  LegParameters p = src.parameters;
  p.control_rate = 1.0 / step;
  LegEngine copy(p, &simulator);
  *copy.units_ = src;
  EngineUnits& s = *copy.units_;
  s.parameters = p;
  s.log.clearOutput();
  s.log.setQuiet(true);
  WheelCommand command;
  command.profile = src.written;
  if (!src.written.empty()) {
    command.right_velocity = src.written.back().rightVelocityAt(src.written.back().end());
    command.left_velocity = src.written.back().leftVelocityAt(src.written.back().end());
  }
  std::string error;
  simulator.write(command, &error);
  WheelReading start;  // field by field: the order of WheelReading's members is easy to mix up
  start.time = src.measured.time;
  start.left_velocity = g.leftJoint(src.measured.vl);
  start.right_velocity = g.rightJoint(src.measured.vr);
  s.odometry.reset(start);
  // The current period was planned with the real period: its end is the copy's first tick.
  TickSchedule schedule;
  schedule.start = src.measured.time + src.parameters.controlPeriod();
  schedule.rate = 1.0 / step;
  schedule.last_tick = horizon < src.parameters.controlPeriod()
                           ? -1
                           : static_cast<long long>(std::floor(
                                 (horizon - src.parameters.controlPeriod()) / step + 1e-9));
  out.push_back(measuredSample(src));
  runToRest(copy, schedule, [&](double) {
    for (const PathSample& sample : copy.takePathSamples()) out.push_back(sample);
  });
  return out;
}

}  // namespace core
}  // namespace yamabico_leg
