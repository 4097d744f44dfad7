// Helpers shared by the benchmark programs under bench/ (header-only, ROS-free, core only).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "yamabico_leg/core/ideal_encoders.h"
#include "yamabico_leg/core/kinematic_simulator.h"
#include "yamabico_leg/core/leg_engine.h"
#include "yamabico_leg/core/wheel_interface.h"

namespace yamabico_leg {
namespace bench {

// Ideal encoders without ground truth: isolates the engine's own cost in the tick benchmarks.
using LoopbackDriver = core::IdealEncoders;

// A decorator that forwards to another driver and records every reading and every written
// command (the encoder stream and the set-points of each period).
class RecordingDriver : public core::WheelInterface {
 public:
  explicit RecordingDriver(core::WheelInterface* inner) : inner_(inner) {}
  bool read(double time, core::WheelReading* reading, std::string* error) override {
    const bool ok = inner_->read(time, reading, error);
    if (ok) readings.push_back(*reading);
    return ok;
  }
  bool write(const core::WheelCommand& command, std::string* error) override {
    commands.push_back(command);
    return inner_->write(command, error);
  }

  std::vector<core::WheelReading> readings;
  std::vector<core::WheelCommand> commands;  // commands[i] was written after readings[i]

 private:
  core::WheelInterface* inner_;
};

// A driver call, in order: the encoder read at `time`, or a written command.
struct DriverOp {
  bool is_read = true;
  double time = 0.0;
  core::WheelCommand command;
};

// Records the sequence of driver calls (reads and writes) while forwarding them, so a run can be
// replayed into a fresh simulator (truthAt below).
class OpRecorder : public core::WheelInterface {
 public:
  explicit OpRecorder(core::WheelInterface* inner) : inner_(inner) {}
  bool read(double time, core::WheelReading* reading, std::string* error) override {
    ops.push_back(DriverOp{true, time, {}});
    return inner_->read(time, reading, error);
  }
  bool write(const core::WheelCommand& command, std::string* error) override {
    ops.push_back(DriverOp{false, 0.0, command});
    return inner_->write(command, error);
  }
  std::vector<DriverOp> ops;

 private:
  core::WheelInterface* inner_;
};

// Ground truth at the given instants (ascending) of a recorded run: replays the recorded driver
// calls into a fresh simulator with the same geometry and options, reading it also at each instant
// (an extra read does not change the motion: the simulator integrates piece by piece).
inline std::vector<core::PathState> truthAt(const std::vector<DriverOp>& ops, double tread,
                                            double wheel_radius,
                                            const core::SimulatorOptions& options,
                                            const std::vector<double>& instants) {
  core::KinematicSimulator sim(tread, wheel_radius, options);
  std::vector<core::PathState> out;
  std::size_t next = 0;
  core::WheelReading reading;
  std::string error;
  auto readInstantsUpTo = [&](double t) {
    while (next < instants.size() && instants[next] <= t) {
      sim.read(instants[next], &reading, &error);
      out.push_back(sim.truePose());
      ++next;
    }
  };
  for (const DriverOp& op : ops) {
    if (op.is_read) {
      readInstantsUpTo(op.time);
      sim.read(op.time, &reading, &error);
    } else {
      sim.write(op.command, &error);
    }
  }
  readInstantsUpTo(std::numeric_limits<double>::infinity());
  return out;
}

// The naive rule, for comparison: a tick-level controller that tests a command's condition only
// at the ticks (on the simulator's ground truth, i.e. with perfect odometry) and switches to the
// next command at the first tick where it holds. Between switches it holds the target wheel
// speeds, reaching them with the engine's uniform synchronized acceleration (the ramp is written
// exactly as a profile, so the only difference to the engine is where the switch happens).
class NaiveController {
 public:
  struct Command {
    double right = 0.0;  // target wheel surface speeds, m/s
    double left = 0.0;
    enum class Quantity { kSSO, kDDO, kXXO, kSpeed } quantity = Quantity::kSSO;
    double k = 0.0;
  };
  // The value of a command's quantity at its termination tick (against the latch of its start).
  struct Termination {
    double time = 0.0;
    double value = 0.0;
  };

  NaiveController(const core::LegParameters& p, core::KinematicSimulator* sim) : p_(p), sim_(sim) {}

  // Runs the commands in order from rest at t = 0, ticking at p.control_rate, then holds 0 until
  // at rest (or max_seconds).
  std::vector<Termination> run(const std::vector<Command>& commands, double max_seconds) {
    std::vector<Termination> out;
    std::size_t index = 0;
    bool started = false;
    int side = 0;
    core::PathState latch;
    const double period = 1.0 / p_.control_rate;
    const long long last = static_cast<long long>(std::ceil(max_seconds * p_.control_rate));
    core::WheelReading reading;
    std::string error;
    for (long long k = 0; k <= last; ++k) {
      const double t = static_cast<double>(k) * period;
      sim_->read(t, &reading, &error);
      const core::PathState& truth = sim_->truePose();
      // Test at the tick; possibly several switches at one tick.
      while (index < commands.size()) {
        const Command& c = commands[index];
        if (!started) {
          started = true;
          latch = truth;
          setTargets(c.right, c.left);
          const double v0 = value(c, truth, latch);
          side = v0 < c.k ? +1 : -1;
          if (std::abs(v0 - c.k) <= 1e-9) side = 0;
        }
        const double v = value(c, truth, latch);
        if (side == 0 || side * (v - c.k) >= 0.0) {
          out.push_back(Termination{t, v});
          ++index;
          started = false;
          if (index == commands.size()) setTargets(0.0, 0.0);
          continue;
        }
        break;
      }
      writePeriod(t, period);
      if (index == commands.size() && right_.speed == 0.0 && left_.speed == 0.0 &&
          reading.left_velocity == 0.0 && reading.right_velocity == 0.0) {
        break;
      }
    }
    return out;
  }

 private:
  struct Wheel {
    double speed = 0.0, acceleration = 0.0, remaining = 0.0, target = 0.0;
  };

  double value(const Command& c, const core::PathState& truth, const core::PathState& latch) {
    switch (c.quantity) {
      case Command::Quantity::kSSO:
        return truth.s - latch.s;
      case Command::Quantity::kDDO:
        return truth.theta - latch.theta;
      case Command::Quantity::kXXO:
        return truth.x - latch.x;
      case Command::Quantity::kSpeed:
        return 0.5 * (right_.speed + left_.speed);
    }
    return 0.0;
  }

  void setTargets(double right, double left) {
    const double duration =
        std::max(std::abs(right - right_.speed), std::abs(left - left_.speed)) / p_.acceleration;
    for (auto [w, target] : {std::pair<Wheel*, double>{&right_, right}, {&left_, left}}) {
      w->target = target;
      const double change = target - w->speed;
      w->remaining = change == 0.0 ? 0.0 : duration;
      w->acceleration = change == 0.0 ? 0.0 : change / duration;
    }
  }

  // The profile of [t, t + period]: the ramp (if any) and then the constant target.
  void writePeriod(double t, double period) {
    const double r = p_.wheel_radius;
    core::WheelCommand command;
    const double ramp = std::min(period, std::max(right_.remaining, left_.remaining));
    if (ramp > 0.0) {
      command.profile.push_back(core::WheelSegment{t, ramp, left_.speed / r, right_.speed / r,
                                                   left_.acceleration / r,
                                                   right_.acceleration / r});
    }
    for (Wheel* w : {&right_, &left_}) {
      if (w->remaining <= 0.0) continue;
      if (ramp >= w->remaining * (1.0 - 1e-12)) {
        w->speed = w->target;
        w->acceleration = 0.0;
        w->remaining = 0.0;
      } else {
        w->speed += w->acceleration * ramp;
        w->remaining -= ramp;
      }
    }
    if (ramp < period) {
      command.profile.push_back(
          core::WheelSegment{t + ramp, period - ramp, left_.speed / r, right_.speed / r, 0.0, 0.0});
    }
    command.left_velocity = left_.speed / r;
    command.right_velocity = right_.speed / r;
    std::string error;
    sim_->write(command, &error);
  }

  core::LegParameters p_;
  core::KinematicSimulator* sim_;
  Wheel right_, left_;
};

// Ticks the engine at t_k = k / rate (computed, not accumulated) until the queue is done and the
// robot is at rest, or `max_seconds` have passed. Collects every reply. Returns the time reached.
inline double runToRest(core::LegEngine* engine, double rate, double max_seconds,
                        std::vector<core::Reply>* replies) {
  const long long last = static_cast<long long>(std::ceil(max_seconds * rate));
  double t = 0.0;
  for (long long k = 0; k <= last; ++k) {
    t = static_cast<double>(k) / rate;
    engine->tick(t);
    for (core::Reply& r : engine->takeReplies()) {
      if (replies) replies->push_back(std::move(r));
    }
    engine->takePathSamples();
    if (k > 0 && !engine->busy() && engine->atRest()) break;
  }
  return t;
}

// "1.23e-16" style, and "0" for exact zero.
inline std::string sci(double value, int digits = 2) {
  if (value == 0.0) return "0";
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*e", digits, value);
  return buffer;
}

inline std::string fixed(double value, int digits = 3) {
  char buffer[64];
  std::snprintf(buffer, sizeof(buffer), "%.*f", digits, value);
  return buffer;
}

// A markdown table printed row by row.
inline void printRow(const std::vector<std::string>& cells) {
  std::string line = "|";
  for (const std::string& c : cells) line += " " + c + " |";
  std::printf("%s\n", line.c_str());
}
inline void printHeader(const std::vector<std::string>& cells) {
  printRow(cells);
  std::vector<std::string> rule(cells.size(), "---:");
  rule[0] = "---";
  printRow(rule);
}

}  // namespace bench
}  // namespace yamabico_leg
