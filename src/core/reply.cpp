#include "yamabico_leg/core/reply.h"

#include <algorithm>

namespace yamabico_leg {
namespace core {

std::string shownText(std::string_view raw, std::size_t max_bytes) {
  static const char kHex[] = "0123456789abcdef";
  const std::size_t n = std::min(raw.size(), max_bytes);
  std::string result;
  result.reserve(n + kMaxShownMarkerBytes);
  for (std::size_t i = 0; i < n; ++i) {
    const unsigned char c = static_cast<unsigned char>(raw[i]);
    if (c >= 0x20 && c < 0x7f) {
      result += static_cast<char>(c);
    } else {
      result += "\\x";
      result += kHex[c >> 4];
      result += kHex[c & 0xf];
    }
  }
  if (raw.size() > n) result += "... (" + std::to_string(raw.size()) + " bytes)";
  return result;
}

std::string shownName(std::string_view name) { return shownText(name, kMaxShownNameChars); }

std::string boundedDetail(std::string detail) {
  if (detail.size() <= kMaxReplyDetailBytes) return detail;
  // Our own text (numbers, words, names already cut): cut as is, with the marker.
  const std::size_t size = detail.size();
  detail.resize(kMaxReplyDetailBytes);
  detail.shrink_to_fit();
  return detail + "... (" + std::to_string(size) + " bytes)";
}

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
  if (tag.size() <= kMaxTagBytes) r.tag = std::move(tag);
  r.detail = boundedDetail(std::move(detail));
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
