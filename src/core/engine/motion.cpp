#include "yamabico_leg/core/engine/motion.h"

#include <cmath>

#include "yamabico_leg/core/number_text.h"

namespace yamabico_leg {
namespace core {
namespace engine {
std::string ExecutingMotion::start(QueuedCommand queued, const PathState& pose,
                                   const CoordinateBase& base, TransientProfiler* profiler,
                                   const LegParameters& parameters, bool quiet) {
  id_ = queued.id;
  command_ = std::move(queued.command);
  armed_.clear();
  stop_ = -1;
  braking_ = false;
  // Latch the references of the variables this command affects (doc/semantics.md, offsets).
  switch (command_.operation) {
    case Operation::kGoStraight:
      latch_.x0 = pose.x;
      latch_.y0 = pose.y;
      latch_.s0 = pose.s;
      break;
    case Operation::kTurn:
      latch_.x0 = pose.x;
      latch_.y0 = pose.y;
      latch_.d0 = pose.theta;
      latch_.s0 = pose.s;
      break;
    case Operation::kSpin:
      latch_.d0 = pose.theta;
      break;
  }
  const WheelTargets targets =
      wheelTargetSpeeds(command_, parameters.halfTread(), parameters.max_wheel_speed);
  std::string note;
  if (targets.limited && !quiet) {
    note = "speed limited: wheel targets " +
           formatNumber(targets.requested_right, NumberFormat::kShort) + ", " +
           formatNumber(targets.requested_left, NumberFormat::kShort) + " m/s scaled by " +
           formatNumber(targets.factor, NumberFormat::kShort) + " to max_wheel_speed " +
           formatNumber(parameters.max_wheel_speed, NumberFormat::kShort) + " m/s";
  }
  profiler->setTargets(targets.right, targets.left);
  const ConditionModel model(profiler->piece(), pose, profiler->constantSpeed(), parameters, base);
  for (const TerminatingCondition& tc : command_.until) {
    ArmedCondition armed;
    armed.condition = tc;
    if (tc.kind == TerminatingCondition::Kind::kVariable ||
        tc.kind == TerminatingCondition::Kind::kSpeed) {
      // Armed on the side of the value at the start (doc/semantics.md, terminating conditions).
      const double v0 = model.value(tc, latch_, spin());
      const double k = model.target(tc);
      armed.side = v0 < k ? +1 : -1;
      if (std::abs(v0 - k) <= kArmTolerance) armed.side = 0;  // satisfied at once
    }
    armed_.push_back(armed);
  }
  if (command_.stop) stop_ = 0;
  return note;
}

void ExecutingMotion::idle(TransientProfiler* profiler) {
  clear();
  profiler->setTargets(0.0, 0.0);
}

void ExecutingMotion::clear() {
  id_ = 0;
  command_ = MotionCommand{};
  armed_.clear();
  stop_ = -1;
  braking_ = false;
}

std::optional<std::size_t> ExecutingMotion::satisfiedNow(const ConditionModel& model) const {
  for (std::size_t i = 0; i < armed_.size(); ++i) {
    const ArmedCondition& a = armed_[i];
    if (a.side == 0) return i;
    if (skipped(i)) continue;
    const std::optional<double> t = model.locate(a, latch_, spin(), 0.0);
    if (t && *t == 0.0) return i;
  }
  return std::nullopt;
}

std::optional<ExecutingMotion::Reached> ExecutingMotion::firstReached(const ConditionModel& model,
                                                                      double h) const {
  std::optional<Reached> first;
  for (std::size_t i = 0; i < armed_.size(); ++i) {
    if (skipped(i)) continue;
    // Each search stops at the earliest instant found so far.
    const std::optional<double> t =
        model.locate(armed_[i], latch_, spin(), first ? first->time : h);
    if (t && (!first || *t < first->time)) first = Reached{i, *t};
  }
  return first;
}

std::optional<double> ExecutingMotion::brakeInstant(const ConditionModel& model, double h) const {
  if (stop_ < 0 || braking_) return std::nullopt;
  return model.locateBrake(stopCondition(), latch_, h);
}

void ExecutingMotion::beginBrake(TransientProfiler* profiler) {
  // Uniform deceleration at `acceleration`, a limit that is never exceeded: when the command
  // starts already inside its braking distance the robot comes to rest past the target, and the
  // TERMINATED reply says by how much.
  profiler->setTargets(0.0, 0.0);
  braking_ = true;
}

}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
