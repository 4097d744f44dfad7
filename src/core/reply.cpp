#include "yamabico_leg/core/reply.h"

namespace yamabico_leg {
namespace core {

const char* replyKindName(Reply::Kind kind) {
  switch (kind) {
    case Reply::Kind::kAccepted:
      return "ACCEPTED";
    case Reply::Kind::kStarted:
      return "STARTED";
    case Reply::Kind::kTerminated:
      return "TERMINATED";
    case Reply::Kind::kCancelled:
      return "CANCELLED";
    case Reply::Kind::kAborted:
      return "ABORTED";
    case Reply::Kind::kValue:
      return "VALUE";
    case Reply::Kind::kSignal:
      return "SIGNAL";
    case Reply::Kind::kError:
      return "ERROR";
  }
  return "?";
}

}  // namespace core
}  // namespace yamabico_leg
