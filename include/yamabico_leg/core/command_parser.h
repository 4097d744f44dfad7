// The command language of doc/contract.md section 3: the paper's BNF (section 2.1) made concrete.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "yamabico_leg/core/motion_command.h"

namespace yamabico_leg {
namespace core {

// Longest accepted text (doc/contract.md 3.1).
constexpr std::size_t kMaxCommandTextBytes = 64 * 1024;
// Deepest nesting of parentheses and unary signs in one value; deeper is an error (not a crash).
constexpr int kMaxExpressionDepth = 64;

// 1-based line and column (columns count bytes) of the first character of a token.
struct SourceLocation {
  int line = 1;
  int column = 1;
};

struct ParsedCommand {
  Command command;
  SourceLocation location;  // where the command begins
};

struct ParseError {
  SourceLocation location;
  std::string offending;  // the text found there ("cm", "gostrait", "end of text")
  std::string expected;   // what would have been accepted ("an angle unit", "'in'")
  std::string detail;     // optional extra explanation ("DDO expects an angle")

  // "line:column: <detail or 'unexpected'>: got '<offending>', expected <expected>"
  std::string message() const;
};

struct ParseResult {
  std::vector<ParsedCommand> commands;
  std::optional<ParseError> error;  // set: the whole text is rejected, `commands` is empty

  bool ok() const { return !error.has_value(); }
};

// Parses a whole command sequence. Never throws; any error rejects the whole text.
ParseResult parseCommandSequence(std::string_view text);

}  // namespace core
}  // namespace yamabico_leg
