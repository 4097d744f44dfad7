#include "teleop_keymap.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace yamabico_leg {
namespace tools {

namespace {

constexpr double kStepUp = 1.1;    // one speed step: +10 %
constexpr double kStepDown = 0.9;  // one speed step: -10 %
constexpr char kCtrlC = 0x03;
constexpr char kEscape = 0x1b;

bool PositiveFinite(double value) { return std::isfinite(value) && value > 0.0; }

KeyAction Move(int linear_sign, int angular_sign) {
  KeyAction action;
  action.kind = KeyAction::Kind::kMove;
  action.linear_sign = linear_sign;
  action.angular_sign = angular_sign;
  return action;
}

KeyAction Scale(double speed_factor, double turn_factor) {
  KeyAction action;
  action.kind = KeyAction::Kind::kScale;
  action.speed_factor = speed_factor;
  action.turn_factor = turn_factor;
  return action;
}

KeyAction OfKind(KeyAction::Kind kind) {
  KeyAction action;
  action.kind = kind;
  return action;
}

}  // namespace

std::string ValidateTeleopSettings(const TeleopSettings& settings) {
  if (!PositiveFinite(settings.max_speed)) return "~max_speed must be > 0 (m/s)";
  if (!PositiveFinite(settings.max_turn)) return "~max_turn must be > 0 (rad/s)";
  if (!PositiveFinite(settings.speed) || settings.speed > settings.max_speed) {
    return "~speed must be > 0 and <= ~max_speed (m/s)";
  }
  if (!PositiveFinite(settings.turn) || settings.turn > settings.max_turn) {
    return "~turn must be > 0 and <= ~max_turn (rad/s)";
  }
  if (!PositiveFinite(settings.key_timeout)) return "~key_timeout must be > 0 (s)";
  if (!PositiveFinite(settings.rate)) return "~rate must be > 0 (Hz)";
  return "";
}

KeyAction ActionOfKey(char key) {
  switch (key) {
    case 'i':
      return Move(+1, 0);
    case ',':
      return Move(-1, 0);
    case 'j':
      return Move(0, +1);
    case 'l':
      return Move(0, -1);
    case 'u':
      return Move(+1, +1);
    case 'o':
      return Move(+1, -1);
    // Backing up: the arc on the same side as the key (a car reversing with the wheel turned).
    case 'm':
      return Move(-1, -1);
    case '.':
      return Move(-1, +1);
    case 'k':
    case ' ':
      return OfKind(KeyAction::Kind::kStop);
    case 'q':
      return Scale(kStepUp, kStepUp);
    case 'z':
      return Scale(kStepDown, kStepDown);
    case 'w':
      return Scale(kStepUp, 1.0);
    case 'x':
      return Scale(kStepDown, 1.0);
    case 'e':
      return Scale(1.0, kStepUp);
    case 'c':
      return Scale(1.0, kStepDown);
    case kCtrlC:
      return OfKind(KeyAction::Kind::kQuit);
    default:
      return KeyAction{};
  }
}

std::string TeleopHelpText() {
  return "leg_teleop: hold a key to move (publishes cmd_vel while the key repeats)\n"
         "   u    i    o      i / up: forward     , / down: back\n"
         "   j    k    l      j / left: turn left l / right: turn right\n"
         "   m    ,    .      u o m .: arcs       k or space: stop\n"
         "q/z: speed and turn +-10%   w/x: speed only   e/c: turn only   Ctrl-C: quit\n";
}

std::optional<char> KeyDecoder::Feed(char byte) {
  switch (state_) {
    case State::kText:
      if (byte == kEscape) {
        state_ = State::kEscape;
        return std::nullopt;
      }
      return byte;
    case State::kEscape:
      if (byte == '[' || byte == 'O') {
        state_ = State::kSequence;
        return std::nullopt;
      }
      // A lone ESC (the Escape key) followed by a key: drop the ESC, keep the key.
      state_ = State::kText;
      return Feed(byte);
    case State::kSequence:
      // Parameter and intermediate bytes (0x20-0x3f) continue a sequence, a final byte ends it.
      if (byte >= 0x20 && byte <= 0x3f) return std::nullopt;
      state_ = State::kText;
      switch (byte) {
        case 'A':
          return 'i';
        case 'B':
          return ',';
        case 'C':
          return 'l';
        case 'D':
          return 'j';
        default:
          return std::nullopt;
      }
  }
  return std::nullopt;
}

TeleopController::TeleopController(const TeleopSettings& settings)
    : settings_(settings), speed_(settings.speed), turn_(settings.turn) {}

KeyAction TeleopController::Press(char key, double now) {
  const KeyAction action = ActionOfKey(key);
  switch (action.kind) {
    case KeyAction::Kind::kMove: {
      const bool repeat = holding_ && Held(now) && key == held_key_;
      if (!repeat) {
        // A new hold (or another motion key): its velocity goes out at once.
        held_key_ = key;
        linear_sign_ = action.linear_sign;
        angular_sign_ = action.angular_sign;
        last_publish_time_.reset();
      }
      holding_ = true;
      zero_pending_ = false;
      last_key_time_ = now;
      break;
    }
    case KeyAction::Kind::kStop:
      holding_ = false;
      held_key_ = 0;
      zero_pending_ = true;
      break;
    case KeyAction::Kind::kScale:
      speed_ = std::min(speed_ * action.speed_factor, settings_.max_speed);
      turn_ = std::min(turn_ * action.turn_factor, settings_.max_turn);
      break;
    case KeyAction::Kind::kQuit:
    case KeyAction::Kind::kNone:
      break;
  }
  return action;
}

bool TeleopController::Held(double now) const {
  return holding_ && now - last_key_time_ < settings_.key_timeout;
}

Velocity TeleopController::HeldVelocity() const {
  return Velocity{linear_sign_ * speed_, angular_sign_ * turn_};
}

std::optional<Velocity> TeleopController::Due(double now) {
  const double period = 1.0 / settings_.rate;
  if (holding_) {
    if (!Held(now)) {
      holding_ = false;
      last_sent_ = Velocity{};
      return last_sent_;
    }
    if (last_publish_time_ && now < *last_publish_time_ + period) return std::nullopt;
    // Keep the phase of the rate (no drift from late wake-ups) unless a whole period was missed.
    last_publish_time_ = (last_publish_time_ && now < *last_publish_time_ + 2.0 * period)
                             ? *last_publish_time_ + period
                             : now;
    last_sent_ = HeldVelocity();
    return last_sent_;
  }
  if (zero_pending_) {
    zero_pending_ = false;
    last_sent_ = Velocity{};
    return last_sent_;
  }
  return std::nullopt;
}

double TeleopController::NextWakeUp(double now) const {
  if (zero_pending_) return now;
  if (!holding_) return std::numeric_limits<double>::infinity();
  if (!last_publish_time_) return now;
  const double release = last_key_time_ + settings_.key_timeout;
  return std::max(now, std::min(*last_publish_time_ + 1.0 / settings_.rate, release));
}

std::string TeleopController::StatusLine(double now) const {
  char line[200];
  const char* state = Held(now) ? "held" : "idle";
  const char key = Held(now) ? held_key_ : '-';
  std::snprintf(line, sizeof line,
                "speed %.3f m/s (max %.3f)  turn %.3f rad/s (max %.3f)  %s '%c'  cmd_vel "
                "v %+.3f m/s  w %+.3f rad/s",
                speed_, settings_.max_speed, turn_, settings_.max_turn, state, key,
                last_sent_.linear, last_sent_.angular);
  return line;
}

std::string FitToTerminal(const std::string& line, int columns) {
  if (columns <= 0 || static_cast<int>(line.size()) < columns) return line;
  return line.substr(0, static_cast<std::size_t>(columns - 1));
}

}  // namespace tools
}  // namespace yamabico_leg
