#include "size_checks.h"

#include "heap_trim.h"
#include "yamabico_leg/core/command_parser.h"
#include "yamabico_leg/core/motion_command.h"
#include "yamabico_leg/core/reply.h"

namespace yamabico_leg {

std::optional<std::string> oversizedText(const std::string& text) {
  if (text.size() <= core::kMaxCommandTextBytes) return std::nullopt;
  HeapTrim::process().noteOversizedNow();
  return core::parseCommandSequence(text).error->message();
}

std::optional<std::string> oversizedTag(const std::string& tag, const std::string& what) {
  if (tag.size() <= core::kMaxTagBytes) return std::nullopt;
  HeapTrim::process().noteOversizedNow();
  return what + ": tag must be at most " + std::to_string(core::kMaxTagBytes) + " bytes, got " +
         std::to_string(tag.size()) + " (tag '" + core::shownName(tag) +
         "'); the command is rejected";
}

}  // namespace yamabico_leg
