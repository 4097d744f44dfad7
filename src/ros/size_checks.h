// The size checks of doc/contract.md 8 "Sizes" on what a client sends (a text over 64 KiB, a tag
// over 256 bytes), made on the receiving (spinner) thread before anything is copied to the
// control thread. One place for leg/command, leg/command_text, leg/execute and leg/sequence.
// An oversized input is also noted for HeapTrim (the heap's free pages go back after the flood).
//
// Free functions, any thread.
#pragma once

#include <optional>
#include <string>

namespace yamabico_leg {

// The message of a text longer than the language allows (the parser's own message, with the
// line:column where the limit falls; it reads only the first kMaxCommandTextBytes), or nothing.
std::optional<std::string> oversizedText(const std::string& text);

// The message of a tag longer than kMaxTagBytes, or nothing. `what` names the command in the
// message ("leg/command", "leg/sequence: commands[2]").
std::optional<std::string> oversizedTag(const std::string& tag, const std::string& what);

}  // namespace yamabico_leg
