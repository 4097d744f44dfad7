// The command language of doc/contract.md section 3 (the paper's BNF, section 2.1, made concrete):
// a hand-written lexer and recursive-descent parser.
//
// Values and units. A value is an arithmetic expression of numbers, `pi`, + - * /, unary signs and
// parentheses. A unit may follow a number or `pi` (with or without a space: `90deg`, `90 deg`,
// `30 cm/s`, `30 cm / s`), never a parenthesised expression. Each unit converts the number it
// follows to SI before any arithmetic, and must be of the slot's kind (`until DDO = 5 cm` is an
// error). A number without a unit is SI, so `1 m + 50 cm` is 1.5 and `1 m + 0.5` is 1.5 too. To
// keep the result of the slot's kind, a product may have a unit on one factor only (`2 * 90deg`,
// not `1 m * 1 m`) and a divisor may not carry a unit (`pi rad / 2`, not `1 m / 2 cm`). Unit names
// are case-insensitive like every other word. Any division by zero or overflow makes the value
// invalid, even where later arithmetic would bring it back to a finite number (`1/(1/0)`).
//
// Lines. A newline ends a command, like `;`: a command cannot span lines.
#include "yamabico_leg/core/command_parser.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <locale>
#include <sstream>

#include "yamabico_leg/core/reply.h"

namespace yamabico_leg {
namespace core {
namespace {

constexpr double kPi = 3.14159265358979323846;

const char kEndOfText[] = "end of text";
const char kEndOfLine[] = "end of line";
const char kTooLongPrefix[] = "a text of ";  // "a text of 70000 bytes"

enum class Tok {
  kEnd,
  kNewline,
  kSemicolon,
  kIdent,
  kNumber,
  kLParen,
  kRParen,
  kComma,
  kEquals,
  kPlus,
  kMinus,
  kStar,
  kSlash,
  kInvalid,  // a lexical error; tokenizing stops after it
};

struct Token {
  Tok kind = Tok::kEnd;
  std::size_t offset = 0;  // first byte in the text
  std::size_t length = 0;
  SourceLocation location;
  double number = 0.0;             // kNumber
  const char* problem = nullptr;   // kInvalid: "unexpected character", "malformed number", ...
  const char* expected = nullptr;  // kInvalid: what it should have been, if the lexer knows
};

bool isDigit(char c) { return c >= '0' && c <= '9'; }
bool isIdentStart(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; }
bool isIdentChar(char c) { return isIdentStart(c) || isDigit(c); }

std::string lower(std::string_view text) {
  std::string result(text);
  for (char& c : result) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return result;
}

// Offending text as an error shows it (doc/contract.md 8 "Sizes"): printable ASCII as is, any
// other byte as \xNN, cut at kMaxShownNameChars bytes with "..." and the full length.
std::string shown(std::string_view raw) { return shownText(raw, kMaxShownNameChars); }

std::vector<Token> tokenize(std::string_view text) {
  std::vector<Token> tokens;
  std::size_t pos = 0;
  int line = 1;
  std::size_t line_start = 0;
  const std::size_t n = text.size();
  auto make = [&](Tok kind, std::size_t start, std::size_t length) {
    Token t;
    t.kind = kind;
    t.offset = start;
    t.length = length;
    t.location.line = line;
    t.location.column = static_cast<int>(start - line_start) + 1;
    return t;
  };
  while (pos < n) {
    const char c = text[pos];
    if (c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f') {
      ++pos;
      continue;
    }
    if (c == '#') {  // comment to the end of the line; the newline still separates commands
      while (pos < n && text[pos] != '\n') ++pos;
      continue;
    }
    if (c == '\n') {
      tokens.push_back(make(Tok::kNewline, pos, 1));
      ++pos;
      ++line;
      line_start = pos;
      continue;
    }
    Tok single = Tok::kInvalid;
    switch (c) {
      case ';':
        single = Tok::kSemicolon;
        break;
      case '(':
        single = Tok::kLParen;
        break;
      case ')':
        single = Tok::kRParen;
        break;
      case ',':
        single = Tok::kComma;
        break;
      case '=':
        single = Tok::kEquals;
        break;
      case '+':
        single = Tok::kPlus;
        break;
      case '-':
        single = Tok::kMinus;
        break;
      case '*':
        single = Tok::kStar;
        break;
      case '/':
        single = Tok::kSlash;
        break;
      default:
        break;
    }
    if (single != Tok::kInvalid) {
      tokens.push_back(make(single, pos, 1));
      ++pos;
      continue;
    }
    if (isIdentStart(c)) {
      const std::size_t start = pos;
      while (pos < n && isIdentChar(text[pos])) ++pos;
      tokens.push_back(make(Tok::kIdent, start, pos - start));
      continue;
    }
    if (isDigit(c) || (c == '.' && pos + 1 < n && isDigit(text[pos + 1]))) {
      const std::size_t start = pos;
      while (pos < n && isDigit(text[pos])) ++pos;
      if (pos < n && text[pos] == '.') {
        ++pos;
        while (pos < n && isDigit(text[pos])) ++pos;
      }
      // An exponent only when digits follow, so that `2e` and `1em` lex as a number and a word.
      if (pos < n && (text[pos] == 'e' || text[pos] == 'E')) {
        std::size_t p = pos + 1;
        if (p < n && (text[p] == '+' || text[p] == '-')) ++p;
        if (p < n && isDigit(text[p])) {
          pos = p;
          while (pos < n && isDigit(text[pos])) ++pos;
        }
      }
      if (pos < n && (text[pos] == '.' || isDigit(text[pos]))) {  // "1.5.3", "1e5.2"
        while (pos < n && (text[pos] == '.' || isDigit(text[pos]))) ++pos;
        Token t = make(Tok::kInvalid, start, pos - start);
        t.problem = "malformed number";
        t.expected = "a number such as 1.5, .5 or 2e-3";
        tokens.push_back(t);
        break;
      }
      Token t = make(Tok::kNumber, start, pos - start);
      // The classic locale: "1.5" must not depend on the process's locale.
      std::istringstream in{std::string(text.substr(start, pos - start))};
      in.imbue(std::locale::classic());
      in >> t.number;
      if (in.fail() || !std::isfinite(t.number)) {
        t.kind = Tok::kInvalid;
        t.problem = "number too large";
        t.expected = "a finite number";
        tokens.push_back(t);
        break;
      }
      tokens.push_back(t);
      continue;
    }
    Token t = make(Tok::kInvalid, pos, 1);
    t.problem = "unexpected character";
    tokens.push_back(t);
    break;
  }
  // A text that ends in a lexical error ends with that kInvalid token (the parser stops there);
  // any other ends with kEnd. peek() never reads past the last token.
  if (tokens.empty() || tokens.back().kind != Tok::kInvalid)
    tokens.push_back(make(Tok::kEnd, n, 0));
  return tokens;
}

struct Unit {
  const char* name;
  Quantity quantity;
  double divisor;  // SI value = number / divisor, times pi for deg
  bool times_pi;
};

constexpr Unit kUnits[] = {
    {"m", Quantity::kLength, 1.0, false},     {"cm", Quantity::kLength, 100.0, false},
    {"mm", Quantity::kLength, 1000.0, false}, {"rad", Quantity::kAngle, 1.0, false},
    {"deg", Quantity::kAngle, 180.0, true},
};

const char* unitList(Quantity quantity) {
  switch (quantity) {
    case Quantity::kLength:
      return "a length unit (m, cm, mm)";
    case Quantity::kAngle:
      return "an angle unit (rad, deg)";
    case Quantity::kSpeed:
      return "a speed unit (m/s, cm/s, mm/s)";
  }
  return "a unit";
}

// Words of the language: after a number, one of these is not a misspelt unit but the next part of
// the command (`turn with 0.5 in ...`), left for the caller to accept or reject.
bool isKeyword(const std::string& word) {
  static const char* const kWords[] = {"in",    "with",      "until",  "and",    "stop",
                                       "speed", "str",       "cns",    "pi",     "gostraight",
                                       "turn",  "spin",      "get",    "update", "set",
                                       "reset", "terminate", "cancel", "ssi",    "ddi"};
  for (const char* w : kWords) {
    if (word == w) return true;
  }
  return variableFromName(word).has_value();
}

const char kAfterMotionValue[] = "an operator, 'until', 'and stop', ';' or end of line";
const char kVariableList[] = "a variable (XX, YY, DD, SS, XXO, YYO, DDO, SSO, VR, VL)";

class Parser {
 public:
  explicit Parser(std::string_view text) : text_(text), tokens_(tokenize(text)) {}

  ParseResult parse() {
    ParseResult result;
    while (true) {
      while (peek().kind == Tok::kSemicolon || peek().kind == Tok::kNewline) take();
      if (peek().kind == Tok::kEnd) break;
      if (!parseCommand(&result.commands)) break;
    }
    if (error_) {
      result.commands.clear();
      result.error = error_;
    }
    return result;
  }

 private:
  // Where a value was written, for errors found after it was parsed.
  struct Span {
    SourceLocation location;
    std::string text;
  };
  // What a value is for: its name in messages ("DDO expects an angle") and its kind.
  struct Slot {
    std::string name;
    Quantity quantity;
    const char* follow;  // what may come after the value, for "unknown unit" errors
  };
  struct Operand {
    double value = 0.0;
    bool has_unit = false;
  };

  const Token& peek(std::size_t ahead = 0) const {
    return tokens_[std::min(pos_ + ahead, tokens_.size() - 1)];
  }
  const Token& take() {
    const Token& t = tokens_[pos_];
    if (pos_ + 1 < tokens_.size()) ++pos_;
    return t;
  }
  std::string_view textOf(const Token& t) const { return text_.substr(t.offset, t.length); }
  bool isWord(const Token& t, const char* word) const {
    return t.kind == Tok::kIdent && lower(textOf(t)) == word;
  }
  bool isEndOfCommand(const Token& t) const {
    return t.kind == Tok::kEnd || t.kind == Tok::kSemicolon || t.kind == Tok::kNewline;
  }
  // Source text from token `first` up to the last token taken.
  Span spanFrom(std::size_t first) const {
    Span span;
    span.location = tokens_[first].location;
    if (pos_ > first) {
      const Token& last = tokens_[pos_ - 1];
      span.text = shown(
          text_.substr(tokens_[first].offset, last.offset + last.length - tokens_[first].offset));
    }
    return span;
  }
  std::string offendingText(const Token& t) const {
    if (t.kind == Tok::kEnd) return kEndOfText;
    if (t.kind == Tok::kNewline) return kEndOfLine;
    return shown(textOf(t));
  }

  bool failAt(SourceLocation location, std::string offending, std::string detail,
              std::string expected) {
    if (!error_) {
      ParseError error;
      error.location = location;
      error.offending = std::move(offending);
      error.detail = std::move(detail);
      error.expected = std::move(expected);
      error_ = std::move(error);
    }
    return false;
  }
  // An error at token `t`. A lexical error there takes precedence: it is what is wrong.
  bool fail(const Token& t, std::string detail, std::string expected) {
    if (t.kind == Tok::kInvalid) {
      return failAt(t.location, offendingText(t), t.problem,
                    t.expected ? std::string(t.expected) : std::move(expected));
    }
    return failAt(t.location, offendingText(t), std::move(detail), std::move(expected));
  }
  bool expect(Tok kind, const char* expected) {
    if (peek().kind != kind) return fail(peek(), "", expected);
    take();
    return true;
  }
  bool expectWord(const char* word, const char* expected) {
    if (!isWord(peek(), word)) return fail(peek(), "", expected);
    take();
    return true;
  }
  bool expectEndOfCommand(const char* expected) {
    if (!isEndOfCommand(peek())) return fail(peek(), "", expected);
    return true;
  }
  bool failIssue(const CommandIssue& issue, const Span& span) {
    return failAt(span.location, span.text, issue.message, issue.expected);
  }

  bool parseCommand(std::vector<ParsedCommand>* out) {
    const Token& first = peek();
    ParsedCommand parsed;
    parsed.location = first.location;
    const std::string word = first.kind == Tok::kIdent ? lower(textOf(first)) : "";
    if (word == "gostraight" || word == "turn" || word == "spin") {
      MotionCommand motion;
      motion.operation = word == "gostraight" ? Operation::kGoStraight
                         : word == "turn"     ? Operation::kTurn
                                              : Operation::kSpin;
      take();
      if (!parseMotion(&motion)) return false;
      parsed.command = std::move(motion);
    } else if (word == "get" || word == "update" || word == "set" || word == "reset" ||
               word == "terminate" || word == "cancel") {
      ControlCommand control;
      using Kind = ControlCommand::Kind;
      control.kind = word == "get"         ? Kind::kGet
                     : word == "update"    ? Kind::kUpdate
                     : word == "set"       ? Kind::kSet
                     : word == "reset"     ? Kind::kReset
                     : word == "terminate" ? Kind::kTerminate
                                           : Kind::kCancel;
      take();
      if (!parseControl(&control)) return false;
      parsed.command = control;
    } else {
      return fail(first, first.kind == Tok::kIdent ? "unknown command" : "",
                  "a command (gostraight, turn, spin, get, update, set, reset, terminate or "
                  "cancel)");
    }
    out->push_back(std::move(parsed));
    return true;
  }

  // motion ::= operation "in" value { "until" condition } [ "and" "stop" ]
  bool parseMotion(MotionCommand* command) {
    Span radius_span, speed_span, stop_span;
    std::vector<Span> condition_spans;
    if (command->operation == Operation::kTurn) {
      if (!expectWord("with", "'with' and a radius")) return false;
      if (!parseValue({"'turn with'", Quantity::kLength, "'in'"}, &command->radius, &radius_span)) {
        return false;
      }
    }
    if (!expectWord("in", "'in' and a speed")) return false;
    // Paper 2.2.1: the centre's speed, but the right wheel's speed for spin; m/s either way.
    if (!parseValue({"'in'", Quantity::kSpeed, kAfterMotionValue}, &command->speed, &speed_span))
      return false;
    while (isWord(peek(), "until")) {
      take();
      const std::size_t first = pos_;
      TerminatingCondition condition;
      if (!parseCondition(&condition)) return false;
      command->until.push_back(condition);
      condition_spans.push_back(spanFrom(first));
    }
    if (isWord(peek(), "and")) {
      const std::size_t first = pos_;
      take();
      if (!expectWord("stop", "'stop'")) return false;
      command->stop = true;
      stop_span = spanFrom(first);
      if (isWord(peek(), "until")) {
        return fail(peek(), "'and stop' must come after the last 'until'", "';' or end of line");
      }
    }
    if (!expectEndOfCommand(command->stop ? "';' or end of line"
                                          : "'until', 'and stop', ';' or end of line")) {
      return false;
    }
    if (auto issue = checkMotionCommand(*command)) {
      switch (issue->part) {
        case CommandIssue::Part::kRadius:
          return failIssue(*issue, radius_span);
        case CommandIssue::Part::kCondition:
          if (issue->condition < condition_spans.size()) {
            return failIssue(*issue, condition_spans[issue->condition]);
          }
          return failIssue(*issue, speed_span);
        case CommandIssue::Part::kStop:
          return failIssue(*issue, stop_span);
        default:
          return failIssue(*issue, speed_span);
      }
    }
    return true;
  }

  // condition ::= variable1 "=" value | "speed" "=" value | "STR" | "CNS"
  bool parseCondition(TerminatingCondition* condition) {
    using Kind = TerminatingCondition::Kind;
    const Token& t = peek();
    if (isWord(t, "str") || isWord(t, "cns")) {
      condition->kind = isWord(t, "str") ? Kind::kStraight : Kind::kConstantSpeed;
      take();
      return true;
    }
    if (isWord(t, "speed")) {
      take();
      condition->kind = Kind::kSpeed;
      if (!expect(Tok::kEquals, "'=' after 'speed'")) return false;
      Span ignored;
      return parseValue({"'until speed'", Quantity::kSpeed, kAfterMotionValue}, &condition->value,
                        &ignored);
    }
    const std::optional<Variable> variable =
        t.kind == Tok::kIdent ? variableFromName(textOf(t)) : std::nullopt;
    if (!variable) {
      return fail(t, t.kind == Tok::kIdent ? "unknown variable" : "",
                  std::string("a condition: ") + kVariableList + " '= value', 'speed = value', " +
                      "'STR' or 'CNS'");
    }
    take();
    condition->kind = Kind::kVariable;
    condition->variable = *variable;
    const std::string name = variableName(*variable);
    if (!expect(Tok::kEquals, ("'=' after " + name).c_str())) return false;
    Span ignored;
    return parseValue({name, quantityOf(*variable), kAfterMotionValue}, &condition->value,
                      &ignored);
  }

  // control ::= "get" "(" variable1 ")" | "update" "(" variable2 "," value ")"
  //           | "set" "(" interval "," value ")" | "reset" "(" interval ")" | "terminate" |
  //           "cancel"
  bool parseControl(ControlCommand* command) {
    using Kind = ControlCommand::Kind;
    if (command->kind == Kind::kTerminate || command->kind == Kind::kCancel) {
      return expectEndOfCommand("';' or end of line");
    }
    if (!expect(Tok::kLParen, "'('")) return false;
    Span value_span;
    const Token& name = peek();
    if (command->kind == Kind::kGet || command->kind == Kind::kUpdate) {
      const std::optional<Variable> variable =
          name.kind == Tok::kIdent ? variableFromName(textOf(name)) : std::nullopt;
      if (!variable) {
        return fail(name, name.kind == Tok::kIdent ? "unknown variable" : "", kVariableList);
      }
      command->variable = *variable;
      if (command->kind == Kind::kUpdate) {
        // The variable is checked before the value is read, so that errors come in text order.
        ControlCommand probe = *command;
        probe.value = 0.0;
        if (auto issue = checkControlCommand(probe))
          return fail(name, issue->message, issue->expected);
      }
      take();
    } else {
      const std::optional<Interval> interval =
          name.kind == Tok::kIdent ? intervalFromName(textOf(name)) : std::nullopt;
      if (!interval) {
        return fail(name, name.kind == Tok::kIdent ? "unknown interval" : "",
                    "an interval (SSI or DDI)");
      }
      command->interval = *interval;
      take();
    }
    if (command->kind == Kind::kUpdate || command->kind == Kind::kSet) {
      if (!expect(Tok::kComma, "','")) return false;
      const Slot slot =
          command->kind == Kind::kUpdate
              ? Slot{variableName(command->variable), quantityOf(command->variable), "')'"}
              : Slot{intervalName(command->interval), quantityOf(command->interval), "')'"};
      if (!parseValue(slot, &command->value, &value_span)) return false;
    }
    if (!expect(Tok::kRParen, "')'")) return false;
    if (!expectEndOfCommand("';' or end of line")) return false;
    if (auto issue = checkControlCommand(*command)) return failIssue(*issue, value_span);
    return true;
  }

  bool parseValue(const Slot& slot, double* value, Span* span) {
    const std::size_t first = pos_;
    nonfinite_reason_ = nullptr;
    Operand operand;
    if (!parseSum(slot, 0, &operand)) return false;
    const Token& next = peek();
    if (next.kind == Tok::kNumber || next.kind == Tok::kLParen || isWord(next, "pi")) {
      return fail(next, "missing operator", "an operator (+ - * /)");
    }
    *span = spanFrom(first);
    if (nonfinite_reason_ || !std::isfinite(operand.value)) {
      return failAt(span->location, span->text,
                    std::string("value is not finite (") +
                        (nonfinite_reason_ ? nonfinite_reason_ : "overflow") + ")",
                    "a finite value");
    }
    *value = operand.value;
    return true;
  }

  // sum ::= product { ("+" | "-") product }
  bool parseSum(const Slot& slot, int depth, Operand* out) {
    if (!parseProduct(slot, depth, out)) return false;
    while (peek().kind == Tok::kPlus || peek().kind == Tok::kMinus) {
      const bool plus = take().kind == Tok::kPlus;
      Operand rhs;
      if (!parseProduct(slot, depth, &rhs)) return false;
      out->value = plus ? out->value + rhs.value : out->value - rhs.value;
      out->has_unit = out->has_unit || rhs.has_unit;
      noteNonFinite(out->value, "overflow");
    }
    return true;
  }

  // product ::= unary { ("*" | "/") unary }
  bool parseProduct(const Slot& slot, int depth, Operand* out) {
    if (!parseUnary(slot, depth, out)) return false;
    while (peek().kind == Tok::kStar || peek().kind == Tok::kSlash) {
      const Token& op = take();
      const bool times = op.kind == Tok::kStar;
      Operand rhs;
      if (!parseUnary(slot, depth, &rhs)) return false;
      if (times && out->has_unit && rhs.has_unit) {
        return fail(op, "cannot multiply two values that both carry a unit",
                    "a unit on one factor only");
      }
      if (!times && rhs.has_unit) {
        return fail(op, "cannot divide by a value that carries a unit", "a divisor without a unit");
      }
      if (!times && rhs.value == 0.0 && !nonfinite_reason_) nonfinite_reason_ = "division by zero";
      out->value = times ? out->value * rhs.value : out->value / rhs.value;
      out->has_unit = out->has_unit || rhs.has_unit;
      noteNonFinite(out->value, "overflow");
    }
    return true;
  }

  // unary ::= ("-" | "+") unary | primary
  bool parseUnary(const Slot& slot, int depth, Operand* out) {
    const Token& t = peek();
    if (t.kind == Tok::kMinus || t.kind == Tok::kPlus) {
      if (depth >= kMaxExpressionDepth) return failTooDeep(t);
      take();
      if (!parseUnary(slot, depth + 1, out)) return false;
      if (t.kind == Tok::kMinus) out->value = -out->value;
      return true;
    }
    return parsePrimary(slot, depth, out);
  }

  // primary ::= number [unit] | "pi" [unit] | "(" sum ")"
  bool parsePrimary(const Slot& slot, int depth, Operand* out) {
    const Token& t = peek();
    if (t.kind == Tok::kNumber || isWord(t, "pi")) {
      take();
      out->value = t.kind == Tok::kNumber ? t.number : kPi;
      out->has_unit = false;
      return parseUnit(slot, out);
    }
    if (t.kind == Tok::kLParen) {
      if (depth >= kMaxExpressionDepth) return failTooDeep(t);
      take();
      if (!parseSum(slot, depth + 1, out)) return false;
      if (!expect(Tok::kRParen, "')' or an operator (+ - * /)")) return false;
      const Token& next = peek();
      if (next.kind == Tok::kIdent && findUnit(lower(textOf(next)))) {
        return fail(next, "a unit may only follow a number", "an operator (+ - * /)");
      }
      return true;
    }
    return fail(t, slot.name + " needs a value", "a number, 'pi' or '('");
  }

  static const Unit* findUnit(const std::string& word) {
    for (const Unit& unit : kUnits) {
      if (word == unit.name) return &unit;
    }
    return nullptr;
  }

  // unit ::= "m" | "cm" | "mm" | "rad" | "deg" | ("m" | "cm" | "mm") "/" "s"
  bool parseUnit(const Slot& slot, Operand* out) {
    const Token& t = peek();
    if (t.kind != Tok::kIdent) return true;
    const std::string word = lower(textOf(t));
    const Unit* unit = findUnit(word);
    if (!unit) {
      if (isKeyword(word)) return true;  // the next part of the command
      return fail(t, "unknown unit", std::string(unitList(slot.quantity)) + ", " + slot.follow);
    }
    const std::size_t first = pos_;
    take();
    Quantity quantity = unit->quantity;
    // "/ s" makes a speed of a length unit, with or without spaces: `30 cm/s`, `30 cm / s`.
    if (peek().kind == Tok::kSlash && isWord(peek(1), "s")) {
      take();
      take();
      if (quantity != Quantity::kLength) {  // rad/s, deg/s: no slot takes an angular speed
        const Span span = spanFrom(first);
        return failAt(span.location, span.text,
                      slot.name + " expects " + quantityName(slot.quantity),
                      unitList(slot.quantity));
      }
      quantity = Quantity::kSpeed;
    }
    if (quantity != slot.quantity) {
      const Span span = spanFrom(first);
      return failAt(span.location, span.text, slot.name + " expects " + quantityName(slot.quantity),
                    unitList(slot.quantity));
    }
    // Degrees as (v / 180) * pi: exact for 90, 180, 45, 360 (v * pi / 180 is not always).
    out->value /= unit->divisor;
    if (unit->times_pi) out->value *= kPi;
    out->has_unit = true;
    return true;
  }

  bool failTooDeep(const Token& t) {
    return fail(t, "value nested too deeply",
                "at most " + std::to_string(kMaxExpressionDepth) + " nested parentheses and signs");
  }

  void noteNonFinite(double value, const char* reason) {
    if (!nonfinite_reason_ && !std::isfinite(value)) nonfinite_reason_ = reason;
  }

  std::string_view text_;
  std::vector<Token> tokens_;
  std::size_t pos_ = 0;
  std::optional<ParseError> error_;
  const char* nonfinite_reason_ = nullptr;  // set while parsing a value that went non-finite
};

}  // namespace

std::string ParseError::message() const {
  // Descriptions of what was found are not quoted; text from the command is.
  const bool marker =
      offending == kEndOfText || offending == kEndOfLine || offending.rfind(kTooLongPrefix, 0) == 0;
  std::string text = std::to_string(location.line) + ":" + std::to_string(location.column) + ": ";
  text += detail.empty() ? "unexpected" : detail;
  text += marker ? ": got " + offending : ": got '" + offending + "'";
  if (!expected.empty()) text += ", expected " + expected;
  return text;
}

ParseResult parseCommandSequence(std::string_view text) {
  ParseResult result;
  try {
    if (text.size() > kMaxCommandTextBytes) {
      // Point at the first byte beyond the limit.
      ParseError error;
      int line = 1;
      std::size_t line_start = 0;
      for (std::size_t i = 0; i < kMaxCommandTextBytes; ++i) {
        if (text[i] == '\n') {
          ++line;
          line_start = i + 1;
        }
      }
      error.location.line = line;
      error.location.column = static_cast<int>(kMaxCommandTextBytes - line_start) + 1;
      error.offending = kTooLongPrefix + std::to_string(text.size()) + " bytes";
      error.detail = "text too long";
      error.expected = "at most " + std::to_string(kMaxCommandTextBytes) + " bytes";
      result.error = std::move(error);
      return result;
    }
    return Parser(text).parse();
  } catch (...) {  // std::bad_alloc: the contract is "never throws"
    result.commands.clear();
    ParseError error;
    error.offending = kEndOfText;
    error.detail = "internal error (out of memory)";
    result.error = std::move(error);
    return result;
  }
}

}  // namespace core
}  // namespace yamabico_leg
