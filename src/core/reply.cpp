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

bool isFinal(Reply::Kind kind) {
  return kind == Reply::Kind::kTerminated || kind == Reply::Kind::kCancelled ||
         kind == Reply::Kind::kAborted;
}

Reply makeReply(Reply::Kind kind, double time, const LegVariables& status, uint32_t command_id,
                std::string tag, std::string detail) {
  Reply r;
  r.kind = kind;
  r.command_id = command_id;
  r.tag = std::move(tag);
  r.detail = std::move(detail);
  r.time = time;
  r.status = status;
  return r;
}

Reply makeValueReply(Variable variable, double value, std::string detail, double time,
                     const LegVariables& status) {
  Reply r = makeReply(Reply::Kind::kValue, time, status, 0, {}, std::move(detail));
  r.variable = variableName(variable);
  r.value = value;
  return r;
}

Reply makeValueReply(Interval interval, double value, std::string detail, double time,
                     const LegVariables& status) {
  Reply r = makeValueReply(Variable::kSS, value, std::move(detail), time, status);
  r.variable = intervalName(interval);
  r.interval = interval;
  return r;
}

Reply makeSignalReply(Interval interval, double value, uint32_t command_id, std::string tag,
                      double time, const LegVariables& status) {
  Reply r = makeReply(Reply::Kind::kSignal, time, status, command_id, std::move(tag));
  r.variable = intervalName(interval);
  r.interval = interval;
  r.value = value;
  return r;
}

}  // namespace core
}  // namespace yamabico_leg
