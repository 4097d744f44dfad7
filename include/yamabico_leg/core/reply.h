// Replies of the leg to the brain (paper section 2: termination, a value, an interval signal).
#pragma once

#include <cstdint>
#include <string>

#include "yamabico_leg/core/leg_variables.h"

namespace yamabico_leg {
namespace core {

struct Reply {
  // Same numbering as yamabico_leg/Reply.msg.
  enum class Kind : uint8_t {
    kAccepted = 0,
    kStarted = 1,
    kTerminated = 2,
    kCancelled = 3,
    kAborted = 4,
    kValue = 5,
    kSignal = 6,
    kError = 7,
  };
  Kind kind = Kind::kValue;
  uint32_t command_id = 0;  // the motion command it is about; 0 for control commands and errors
  std::string tag;          // the motion command's tag
  std::string detail;       // condition that ended it, "terminate", speed limit, error message
  std::string variable;     // VALUE / SIGNAL: the variable or interval ("SS", "SSI")
  double value = 0.0;
  double time = 0.0;    // s, the instant of the event (inside a control period)
  LegVariables status;  // at that instant
};

const char* replyKindName(Reply::Kind kind);  // "ACCEPTED", ...

// TERMINATED, CANCELLED and ABORTED end a motion command: each command gets exactly one of them.
inline bool isFinal(Reply::Kind kind) {
  return kind == Reply::Kind::kTerminated || kind == Reply::Kind::kCancelled ||
         kind == Reply::Kind::kAborted;
}

}  // namespace core
}  // namespace yamabico_leg
