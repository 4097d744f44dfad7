// libFuzzer target: the command parser (doc/contract.md 3, 3.1) on arbitrary bytes. Build and run:
// fuzz/run.
//
// Besides "never crashes, never hangs, no sanitizer report", on every input:
// - parsing is deterministic;
// - a rejected text yields no commands and a message "line:column: ..." pointing inside the text;
// - an accepted text is at most 64 KiB, every command passes the command checks (finite values,
//   turn radius != 0, interval > 0, `and stop` where it applies), its location points inside the
//   text, and its describe() text parses back to exactly the same command;
// - any text longer than 64 KiB is rejected (checked on the input repeated past the limit, for a
//   few inputs).
// A violation prints what and abort()s, so libFuzzer keeps the input as a crash.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "yamabico_leg/core/command_parser.h"

using namespace yamabico_leg::core;

namespace {

[[noreturn]] void violated(const std::string& what, std::string_view text) {
  std::fprintf(stderr, "command parser invariant violated: %s\ninput (%zu bytes): %.*s\n",
               what.c_str(), text.size(), static_cast<int>(std::min<std::size_t>(text.size(), 400)),
               text.data());
  std::abort();
}

void require(bool ok, const std::string& what, std::string_view text) {
  if (!ok) violated(what, text);
}

// Lines of the text as the parser counts them (a newline ends a line; columns count bytes).
std::vector<std::size_t> lineLengths(std::string_view text) {
  std::vector<std::size_t> lengths{0};
  for (char c : text) {
    if (c == '\n') {
      lengths.push_back(0);
    } else {
      ++lengths.back();
    }
  }
  return lengths;
}

bool inside(const SourceLocation& at, const std::vector<std::size_t>& lines) {
  if (at.line < 1 || at.column < 1) return false;
  if (static_cast<std::size_t>(at.line) > lines.size()) return false;
  return static_cast<std::size_t>(at.column) <= lines[at.line - 1] + 1;
}

bool same(double a, double b) { return a == b || (std::isnan(a) && std::isnan(b)); }

bool sameCommand(const Command& a, const Command& b) {
  if (a.index() != b.index()) return false;
  if (std::holds_alternative<MotionCommand>(a)) {
    const MotionCommand& x = std::get<MotionCommand>(a);
    const MotionCommand& y = std::get<MotionCommand>(b);
    if (x.operation != y.operation || !same(x.radius, y.radius) || !same(x.speed, y.speed) ||
        x.stop != y.stop || x.until.size() != y.until.size()) {
      return false;
    }
    for (std::size_t i = 0; i < x.until.size(); ++i) {
      const TerminatingCondition& c = x.until[i];
      const TerminatingCondition& d = y.until[i];
      if (c.kind != d.kind) return false;
      if (c.kind == TerminatingCondition::Kind::kVariable && c.variable != d.variable) return false;
      if ((c.kind == TerminatingCondition::Kind::kVariable ||
           c.kind == TerminatingCondition::Kind::kSpeed) &&
          !same(c.value, d.value)) {
        return false;
      }
    }
    return true;
  }
  const ControlCommand& x = std::get<ControlCommand>(a);
  const ControlCommand& y = std::get<ControlCommand>(b);
  if (x.kind != y.kind) return false;
  switch (x.kind) {
    case ControlCommand::Kind::kGet:
      return x.variable == y.variable;
    case ControlCommand::Kind::kUpdate:
      return x.variable == y.variable && same(x.value, y.value);
    case ControlCommand::Kind::kSet:
      return x.interval == y.interval && same(x.value, y.value);
    case ControlCommand::Kind::kReset:
      return x.interval == y.interval;
    default:
      return true;
  }
}

std::string describe(const Command& c) {
  return std::holds_alternative<MotionCommand>(c) ? std::get<MotionCommand>(c).describe()
                                                  : std::get<ControlCommand>(c).describe();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const ParseResult r = parseCommandSequence(text);
  const ParseResult again = parseCommandSequence(text);
  require(r.ok() == again.ok() && r.commands.size() == again.commands.size(),
          "parsing the same text twice differs", text);
  const std::vector<std::size_t> lines = lineLengths(text);
  if (r.ok()) {
    require(size <= kMaxCommandTextBytes, "a text longer than 64 KiB was accepted", text);
    for (std::size_t i = 0; i < r.commands.size(); ++i) {
      const ParsedCommand& pc = r.commands[i];
      require(sameCommand(pc.command, again.commands[i].command), "non-deterministic command",
              text);
      require(inside(pc.location, lines),
              "command location " + std::to_string(pc.location.line) + ":" +
                  std::to_string(pc.location.column) + " outside the text",
              text);
      if (std::holds_alternative<MotionCommand>(pc.command)) {
        const MotionCommand& m = std::get<MotionCommand>(pc.command);
        if (const auto problem = validateMotionCommand(m)) {
          violated("accepted motion command fails validation: " + *problem, text);
        }
        require(std::isfinite(m.speed) && std::isfinite(m.radius), "non-finite motion value", text);
      } else if (const auto problem =
                     validateControlCommand(std::get<ControlCommand>(pc.command))) {
        violated("accepted control command fails validation: " + *problem, text);
      }
      // describe() is the language with SI numbers: it parses back to the same command.
      const std::string d = describe(pc.command);
      const ParseResult back = parseCommandSequence(d);
      require(back.ok(),
              "describe() text '" + d +
                  "' does not parse: " + (back.error ? back.error->message() : std::string()),
              text);
      require(back.commands.size() == 1 && sameCommand(back.commands[0].command, pc.command),
              "describe() text '" + d + "' parses to another command", text);
    }
  } else {
    require(r.commands.empty(), "a rejected text returned commands", text);
    const std::string message = r.error->message();
    const std::string prefix = std::to_string(r.error->location.line) + ":" +
                               std::to_string(r.error->location.column) + ":";
    require(message.rfind(prefix, 0) == 0, "error message '" + message + "' lacks " + prefix, text);
    require(size > kMaxCommandTextBytes || inside(r.error->location, lines),
            "error location " + prefix + " outside the text", text);
    require(message.size() < 4096, "error message of " + std::to_string(message.size()) + " bytes",
            text);
  }
  // Longer than 64 KiB: rejected whatever it says (doc/contract.md 3.1).
  if (size > 0 && size < 256 && data[0] % 16 == 0) {
    std::string big;
    while (big.size() <= kMaxCommandTextBytes) {
      big.append(text);
      big.push_back('\n');
    }
    require(!parseCommandSequence(big).ok(), "a text longer than 64 KiB was accepted", text);
  }
  return 0;
}
