// Commands of the paper's section 2: motion commands (queued in the FIFO) and control commands
// (executed at once, bypassing it).
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "yamabico_leg/core/leg_variables.h"

namespace yamabico_leg {
namespace core {

enum class Operation { kGoStraight, kTurn, kSpin };

// The ranges of command values (doc/semantics.md, value ranges). With every parameter in its own
// range (tread <= 10 m), a command inside them has finite wheel targets: |rts|, |lts| <=
// kMaxCommandSpeed * (1 + 5 m / kMinTurnRadius) < 1e9 m/s before the max_wheel_speed scaling.
// kMaxCoordinate bounds positions, distances and angles (targets and `update` values): below 2^24
// the spacing of doubles is at most 2^-29 = 1.9e-9, so an absolute value (a target, XX, and XXO =
// XX - x0) rounds by at most 9.3e-10, inside the 1e-9 of the contract; SSO and DDO are offsets
// from a base and keep it at any SS and DD (doc/semantics.md "Value ranges"). 2^24 m is 16777 km,
// a year at 0.53 m/s.
constexpr double kMaxCommandSpeed = 100.0;     // m/s, |speed| of a motion command or a speed target
constexpr double kMinTurnRadius = 1e-6;        // m, |radius| of a turn
constexpr double kMaxCoordinate = 16777216.0;  // 2^24 m or rad, |value| of a target or an update
// A tag is echoed in every reply about its command: a bound keeps a reply small (the ROS node
// copies replies to its publisher and history).
constexpr std::size_t kMaxTagBytes = 256;

const char* operationName(Operation operation);  // "gostraight", "turn", "spin"

// <terminating condition> (paper 2.2.1 (5)).
struct TerminatingCondition {
  enum class Kind { kVariable, kSpeed, kStraight, kConstantSpeed };
  Kind kind = Kind::kVariable;
  Variable variable = Variable::kSSO;  // kVariable only
  double value = 0.0;                  // kVariable and kSpeed: the target k, SI units

  // Text in the language, e.g. "SSO = 1.5", "speed = 0", "STR", "CNS".
  std::string describe() const;
};

struct MotionCommand {
  Operation operation = Operation::kGoStraight;
  double radius = 0.0;  // m, turn only; > 0 steers left
  double speed = 0.0;   // m/s: centre speed (gostraight, turn), right wheel speed (spin)
  std::vector<TerminatingCondition> until;  // ends at the first satisfied; empty: never ends
  bool stop = false;                        // extension "and stop" (doc/contract.md 4.6)
  std::string tag;                          // sender's label, echoed in every reply about it

  // Text in the language, e.g. "turn with 0.5 in 0.3 until DDO = 0.785398 and stop".
  std::string describe() const;
};

// The wheel surface speeds (m/s) a motion command drives at (paper 2.2.1 (1)-(3)): for a turn of
// radius R at centre speed v, right (R + half_tread) / R v and left (R - half_tread) / R v. When
// the faster wheel would exceed max_wheel_speed both are scaled by one factor, so the path keeps
// its shape (doc/contract.md 4.2).
struct WheelTargets {
  double right = 0.0;  // after scaling
  double left = 0.0;
  double requested_right = 0.0;  // before scaling
  double requested_left = 0.0;
  double factor = 1.0;  // right / requested_right when limited, else 1
  bool limited = false;
};
WheelTargets wheelTargetSpeeds(const MotionCommand& command, double half_tread,
                               double max_wheel_speed);

// A problem found by checkMotionCommand / checkControlCommand, with the part of the command it is
// about, so that the parser can point at the offending text.
struct CommandIssue {
  enum class Part {
    kRadius,     // MotionCommand::radius
    kSpeed,      // MotionCommand::speed
    kCondition,  // MotionCommand::until[condition]
    kStop,       // MotionCommand::stop
    kVariable,   // ControlCommand::variable / interval
    kValue,      // ControlCommand::value
    kTag,        // MotionCommand::tag
  };
  Part part = Part::kValue;
  std::size_t condition = 0;  // kCondition: index into MotionCommand::until
  std::string message;        // what and why: "turn radius must not be 0 (...)"
  std::string expected;       // what would have been accepted: "a non-zero radius"
};

// The direction in which the command moves SS (variable SS or SSO) or DD (DD or DDO) once at its
// targets: +1 up, -1 down, 0 not at all.
int offsetDirection(const MotionCommand& command, Variable variable);

// Checks what the grammar cannot: finite numbers, turn radius != 0, `and stop` allowed
// (doc/contract.md 3.1, 4.6). Returns an error message, or nothing when the command is valid.
std::optional<std::string> validateMotionCommand(const MotionCommand& command);
// The same check, telling which part is wrong. validateMotionCommand returns its message.
std::optional<CommandIssue> checkMotionCommand(const MotionCommand& command);

struct ControlCommand {
  enum class Kind { kGet, kUpdate, kSet, kReset, kTerminate, kCancel };
  Kind kind = Kind::kGet;
  Variable variable = Variable::kSS;   // get, update
  Interval interval = Interval::kSSI;  // set, reset
  double value = 0.0;                  // update, set

  std::string describe() const;
};

// Checks an update/set value (finite; interval > 0; update only on XX YY DD SS).
std::optional<std::string> validateControlCommand(const ControlCommand& command);
// The same check, telling which part is wrong. validateControlCommand returns its message.
std::optional<CommandIssue> checkControlCommand(const ControlCommand& command);

using Command = std::variant<MotionCommand, ControlCommand>;

}  // namespace core
}  // namespace yamabico_leg
