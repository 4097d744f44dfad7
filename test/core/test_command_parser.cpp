// The command language (doc/contract.md 3, paper 2.1 / 2.3): parsing, units, errors; and the checks
// and text forms of motion_command.h. Expected values are written by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "yamabico_leg/core/command_parser.h"
#include "yamabico_leg/core/motion_command.h"

namespace yamabico_leg {
namespace core {
namespace {

using Kind = TerminatingCondition::Kind;
using ControlKind = ControlCommand::Kind;

constexpr double kHalfPi = 1.5707963267948966;
constexpr double kTwoPi = 6.283185307179586;

class CommandParserTest : public ::testing::Test {
 protected:
  // A text that must parse.
  static std::vector<ParsedCommand> parseOk(const std::string& text) {
    ParseResult result = parseCommandSequence(text);
    EXPECT_TRUE(result.ok()) << "text: " << text << "\nerror: " << result.error->message();
    return result.commands;
  }
  // A text of exactly one motion command.
  static MotionCommand motionOf(const std::string& text) {
    std::vector<ParsedCommand> commands = parseOk(text);
    EXPECT_EQ(commands.size(), 1u) << text;
    if (commands.size() != 1 || !std::holds_alternative<MotionCommand>(commands[0].command)) {
      ADD_FAILURE() << "not one motion command: " << text;
      return {};
    }
    return std::get<MotionCommand>(commands[0].command);
  }
  static ControlCommand controlOf(const std::string& text) {
    std::vector<ParsedCommand> commands = parseOk(text);
    EXPECT_EQ(commands.size(), 1u) << text;
    if (commands.size() != 1 || !std::holds_alternative<ControlCommand>(commands[0].command)) {
      ADD_FAILURE() << "not one control command: " << text;
      return {};
    }
    return std::get<ControlCommand>(commands[0].command);
  }
  // The value of a text "update (XX, <value>)" etc.: the first motion speed or control value.
  static double speedOf(const std::string& value) {
    return motionOf("gostraight in " + value).speed;
  }
  // A text that must be rejected, whole.
  static ParseError errorOf(const std::string& text) {
    ParseResult result = parseCommandSequence(text);
    EXPECT_FALSE(result.ok()) << "text was accepted: " << text;
    EXPECT_TRUE(result.commands.empty()) << text;
    return result.error.value_or(ParseError{});
  }
  static void expectAt(const ParseError& error, int line, int column) {
    EXPECT_EQ(error.location.line, line) << error.message();
    EXPECT_EQ(error.location.column, column) << error.message();
  }
  static void expectContains(const std::string& text, const std::string& part) {
    EXPECT_NE(text.find(part), std::string::npos) << "'" << part << "' not in: " << text;
  }
  static void expectCondition(const TerminatingCondition& condition, Variable variable,
                              double value) {
    EXPECT_EQ(condition.kind, Kind::kVariable);
    EXPECT_EQ(condition.variable, variable);
    EXPECT_DOUBLE_EQ(condition.value, value);
  }
};

// ---------------------------------------------------------------------------------------------
// The paper's examples (2.1, 2.2.1 (4), 2.3), with numbers for its symbols.

TEST_F(CommandParserTest, ParsesPaperMotionExamples) {
  MotionCommand go = motionOf("gostraight in 0.3 until SS0 = 2");
  EXPECT_EQ(go.operation, Operation::kGoStraight);
  EXPECT_DOUBLE_EQ(go.speed, 0.3);
  ASSERT_EQ(go.until.size(), 1u);
  expectCondition(go.until[0], Variable::kSSO, 2.0);
  EXPECT_FALSE(go.stop);

  MotionCommand turn = motionOf("turn with 0.5 in 0.2 until DDO = 0.75");
  EXPECT_EQ(turn.operation, Operation::kTurn);
  EXPECT_DOUBLE_EQ(turn.radius, 0.5);
  EXPECT_DOUBLE_EQ(turn.speed, 0.2);
  ASSERT_EQ(turn.until.size(), 1u);
  expectCondition(turn.until[0], Variable::kDDO, 0.75);

  MotionCommand spin = motionOf("spin in 0.1");
  EXPECT_EQ(spin.operation, Operation::kSpin);
  EXPECT_DOUBLE_EQ(spin.speed, 0.1);
  EXPECT_DOUBLE_EQ(spin.radius, 0.0);
  EXPECT_TRUE(spin.until.empty());  // never ends by itself (paper 2.2.1 (5))
}

TEST_F(CommandParserTest, ParsesPaperControlExamples) {
  // The paper lays its examples out two per line without a separator: a separator is needed.
  ParseError error = errorOf("get (SS)   update (XX, 0)");
  expectAt(error, 1, 12);
  EXPECT_EQ(error.expected, "';' or end of line");
}

TEST_F(CommandParserTest, ParsesPaperControlExamplesOnePerCommand) {
  std::vector<ParsedCommand> commands = parseOk(
      "get (SS); update (XX, 0)\n"
      "set (SSI, 10); reset (DD)\n"
      "terminate; cancel");
  ASSERT_EQ(commands.size(), 6u);
  const ControlCommand get = std::get<ControlCommand>(commands[0].command);
  EXPECT_EQ(get.kind, ControlKind::kGet);
  EXPECT_EQ(get.variable, Variable::kSS);
  const ControlCommand update = std::get<ControlCommand>(commands[1].command);
  EXPECT_EQ(update.kind, ControlKind::kUpdate);
  EXPECT_EQ(update.variable, Variable::kXX);
  EXPECT_DOUBLE_EQ(update.value, 0.0);
  const ControlCommand set = std::get<ControlCommand>(commands[2].command);
  EXPECT_EQ(set.kind, ControlKind::kSet);
  EXPECT_EQ(set.interval, Interval::kSSI);
  EXPECT_DOUBLE_EQ(set.value, 10.0);
  const ControlCommand reset = std::get<ControlCommand>(commands[3].command);
  EXPECT_EQ(reset.kind, ControlKind::kReset);
  EXPECT_EQ(reset.interval, Interval::kDDI);  // the paper's "reset (DD)"
  EXPECT_EQ(std::get<ControlCommand>(commands[4].command).kind, ControlKind::kTerminate);
  EXPECT_EQ(std::get<ControlCommand>(commands[5].command).kind, ControlKind::kCancel);
}

TEST_F(CommandParserTest, AcceptsPaperSpellings) {
  expectCondition(motionOf("gostraight in 1 until XX0 = 1").until[0], Variable::kXXO, 1.0);
  expectCondition(motionOf("gostraight in 1 until YY0 = 1").until[0], Variable::kYYO, 1.0);
  expectCondition(motionOf("gostraight in 1 until DD0 = 1").until[0], Variable::kDDO, 1.0);
  expectCondition(motionOf("gostraight in 1 until SS0 = 1").until[0], Variable::kSSO, 1.0);
  EXPECT_EQ(controlOf("set (SS, 10)").interval, Interval::kSSI);
  EXPECT_EQ(controlOf("set (DD, 1)").interval, Interval::kDDI);
  EXPECT_EQ(controlOf("reset (SS)").interval, Interval::kSSI);
  EXPECT_EQ(controlOf("get (XX0)").variable, Variable::kXXO);
}

TEST_F(CommandParserTest, ParsesTransientExampleOfSection221) {
  // gostraight in v_0 until C0; turn with r_1 in v_0 until C1; turn with -r_2 in v_1 until C2
  std::vector<ParsedCommand> commands = parseOk(
      "gostraight in 0.3 until SSO = 1;\n"
      "turn with 0.5 in 0.3 until DDO = 90deg;\n"
      "turn with -0.4 in 0.2 until DDO = -45deg");
  ASSERT_EQ(commands.size(), 3u);
  const auto& c0 = std::get<MotionCommand>(commands[0].command);
  const auto& c1 = std::get<MotionCommand>(commands[1].command);
  const auto& c2 = std::get<MotionCommand>(commands[2].command);
  EXPECT_EQ(c0.operation, Operation::kGoStraight);
  EXPECT_EQ(c1.operation, Operation::kTurn);
  EXPECT_DOUBLE_EQ(c1.radius, 0.5);
  expectCondition(c1.until[0], Variable::kDDO, kHalfPi);
  EXPECT_EQ(c2.operation, Operation::kTurn);
  EXPECT_DOUBLE_EQ(c2.radius, -0.4);
  EXPECT_DOUBLE_EQ(c2.speed, 0.2);
  expectCondition(c2.until[0], Variable::kDDO, -0.7853981633974483);
  EXPECT_EQ(commands[1].location.line, 2);
  EXPECT_EQ(commands[1].location.column, 1);
  EXPECT_EQ(commands[2].location.line, 3);
}

TEST_F(CommandParserTest, ParsesMovingStraightExamplesOfSection23) {
  // (1): the paper's "until l - l_d" lacks its variable; SSO is meant.
  std::vector<ParsedCommand> one = parseOk(
      "gostraight in 0.4 until SSO = 1.5 - 0.16;\n"
      "gostraight in 0 until speed = 0");
  ASSERT_EQ(one.size(), 2u);
  expectCondition(std::get<MotionCommand>(one[0].command).until[0], Variable::kSSO, 1.34);
  const auto& brake = std::get<MotionCommand>(one[1].command);
  EXPECT_DOUBLE_EQ(brake.speed, 0.0);
  ASSERT_EQ(brake.until.size(), 1u);
  EXPECT_EQ(brake.until[0].kind, Kind::kSpeed);
  EXPECT_DOUBLE_EQ(brake.until[0].value, 0.0);

  // (2)
  std::vector<ParsedCommand> two = parseOk(
      "gostraight in 0.5 until SSO = 1;\n"
      "gostraight in 0.05 until SSO = 2 - 1 - 0.01;\n"
      "gostraight in 0 until speed = 0");
  ASSERT_EQ(two.size(), 3u);
  expectCondition(std::get<MotionCommand>(two[1].command).until[0], Variable::kSSO, 0.99);
  EXPECT_DOUBLE_EQ(std::get<MotionCommand>(two[1].command).speed, 0.05);
}

TEST_F(CommandParserTest, ParsesChangingDirectionExampleOfSection23) {
  std::vector<ParsedCommand> commands = parseOk(
      "spin in 0.2 until DDO = 90deg - 10deg;\n"
      "spin in 0 until speed = 0");
  ASSERT_EQ(commands.size(), 2u);
  const auto& spin = std::get<MotionCommand>(commands[0].command);
  EXPECT_EQ(spin.operation, Operation::kSpin);
  expectCondition(spin.until[0], Variable::kDDO, 1.3962634015954636);  // 80 degrees
  EXPECT_EQ(std::get<MotionCommand>(commands[1].command).until[0].kind, Kind::kSpeed);
}

TEST_F(CommandParserTest, ParsesWalkingDirectionAndLaneChangeExamplesOfSection23) {
  std::vector<ParsedCommand> modify = parseOk(
      "turn with 0.2 in 0.3 until DDO = 10deg / 2;\n"
      "gostraight in 0.3 until SSO = 1");
  ASSERT_EQ(modify.size(), 2u);
  expectCondition(std::get<MotionCommand>(modify[0].command).until[0], Variable::kDDO,
                  0.08726646259971647);  // 5 degrees

  std::vector<ParsedCommand> lane = parseOk(
      "turn with 0.2 in 0.3 until DDO = 20deg/2\n"
      "gostraight in 0.3 until STR\n"
      "turn with -0.2 in 0.3 until DDO = -20deg/2\n"
      "gostraight in 0.3 until STR\n");
  ASSERT_EQ(lane.size(), 4u);
  const auto& back = std::get<MotionCommand>(lane[2].command);
  EXPECT_DOUBLE_EQ(back.radius, -0.2);
  expectCondition(back.until[0], Variable::kDDO, -0.17453292519943295);
  const auto& straight = std::get<MotionCommand>(lane[3].command);
  ASSERT_EQ(straight.until.size(), 1u);
  EXPECT_EQ(straight.until[0].kind, Kind::kStraight);
}

// ---------------------------------------------------------------------------------------------
// Values: units and arithmetic.

TEST_F(CommandParserTest, ConvertsAngleUnitsToRadians) {
  expectCondition(motionOf("spin in 1 until DDO = 90deg").until[0], Variable::kDDO, kHalfPi);
  expectCondition(motionOf("spin in 1 until DDO = 90 deg").until[0], Variable::kDDO, kHalfPi);
  expectCondition(motionOf("spin in 1 until DDO = 180deg").until[0], Variable::kDDO,
                  3.141592653589793);
  expectCondition(motionOf("spin in 1 until DDO = 2 rad").until[0], Variable::kDDO, 2.0);
  expectCondition(motionOf("spin in 1 until DDO = pi rad / 2").until[0], Variable::kDDO, kHalfPi);
  expectCondition(motionOf("spin in 1 until DD = -90deg").until[0], Variable::kDD, -kHalfPi);
}

TEST_F(CommandParserTest, ConvertsLengthAndSpeedUnitsToSi) {
  EXPECT_DOUBLE_EQ(speedOf("30 cm/s"), 0.3);
  EXPECT_DOUBLE_EQ(speedOf("30cm/s"), 0.3);
  EXPECT_DOUBLE_EQ(speedOf("30 cm / s"), 0.3);
  EXPECT_DOUBLE_EQ(speedOf("250 mm/s"), 0.25);
  EXPECT_DOUBLE_EQ(speedOf("1.5 m/s"), 1.5);
  EXPECT_DOUBLE_EQ(motionOf("turn with 1.5 m in 1").radius, 1.5);
  EXPECT_DOUBLE_EQ(motionOf("turn with 50cm in 1").radius, 0.5);
  EXPECT_DOUBLE_EQ(motionOf("turn with 5 mm in 1").radius, 0.005);
  EXPECT_DOUBLE_EQ(controlOf("set (SSI, 10 cm)").value, 0.1);
  EXPECT_DOUBLE_EQ(controlOf("set (DDI, 45 deg)").value, 0.7853981633974483);
  EXPECT_DOUBLE_EQ(controlOf("update (YY, 1 m + 50 cm)").value, 1.5);
  EXPECT_DOUBLE_EQ(controlOf("update (YY, 1 m + 0.5)").value, 1.5);  // no unit: SI
  expectCondition(motionOf("gostraight in 1 until VR = 10 cm/s").until[0], Variable::kVR, 0.1);
}

TEST_F(CommandParserTest, ValuesWithoutUnitsAreSi) {
  EXPECT_DOUBLE_EQ(speedOf("0.3"), 0.3);
  EXPECT_DOUBLE_EQ(motionOf("turn with 2 in 1").radius, 2.0);
  expectCondition(motionOf("spin in 1 until DDO = 3").until[0], Variable::kDDO, 3.0);
}

TEST_F(CommandParserTest, EvaluatesArithmetic) {
  EXPECT_DOUBLE_EQ(speedOf("2*pi"), kTwoPi);
  EXPECT_DOUBLE_EQ(speedOf("-(1+2)*3"), -9.0);
  EXPECT_DOUBLE_EQ(speedOf("1+2*3"), 7.0);
  EXPECT_DOUBLE_EQ(speedOf("(1+2)*3"), 9.0);
  EXPECT_DOUBLE_EQ(speedOf("8/2/2"), 2.0);  // left-associative
  EXPECT_DOUBLE_EQ(speedOf("1-2-3"), -4.0);
  EXPECT_DOUBLE_EQ(speedOf("--1"), 1.0);
  EXPECT_DOUBLE_EQ(speedOf("+2"), 2.0);
  EXPECT_DOUBLE_EQ(speedOf("-pi/2"), -kHalfPi);
  EXPECT_DOUBLE_EQ(speedOf("((((0.25))))"), 0.25);
  EXPECT_DOUBLE_EQ(speedOf("2 * 10 cm/s"), 0.2);
  EXPECT_DOUBLE_EQ(speedOf("10 cm/s * 2"), 0.2);
  EXPECT_DOUBLE_EQ(speedOf("1 m/s / 4"), 0.25);
  EXPECT_DOUBLE_EQ(controlOf("update (DD, 2*pi rad - (1+2)*30 deg)").value, 4.71238898038469);
}

TEST_F(CommandParserTest, ReadsNumberForms) {
  EXPECT_DOUBLE_EQ(speedOf(".5"), 0.5);
  EXPECT_DOUBLE_EQ(speedOf("5."), 5.0);
  EXPECT_DOUBLE_EQ(speedOf("2e-3"), 0.002);
  EXPECT_DOUBLE_EQ(speedOf("2E+1"), 20.0);
  EXPECT_DOUBLE_EQ(speedOf("2e-1m/s"), 0.2);
  EXPECT_DOUBLE_EQ(speedOf("007"), 7.0);
}

// ---------------------------------------------------------------------------------------------
// Lexical structure.

TEST_F(CommandParserTest, KeywordsVariablesAndUnitsAreCaseInsensitive) {
  MotionCommand go = motionOf("GOSTRAIGHT IN 30 CM/S UNTIL sso = 1 M Until Str UNTIL cns");
  EXPECT_EQ(go.operation, Operation::kGoStraight);
  EXPECT_DOUBLE_EQ(go.speed, 0.3);
  ASSERT_EQ(go.until.size(), 3u);
  expectCondition(go.until[0], Variable::kSSO, 1.0);
  EXPECT_EQ(go.until[1].kind, Kind::kStraight);
  EXPECT_EQ(go.until[2].kind, Kind::kConstantSpeed);
  EXPECT_TRUE(motionOf("gostraight in 1 until SSO = 1 AND Stop").stop);

  MotionCommand turn = motionOf("Turn With 1 In 1 until dDo = 90 DEG");
  EXPECT_EQ(turn.operation, Operation::kTurn);
  expectCondition(turn.until[0], Variable::kDDO, kHalfPi);
  EXPECT_EQ(controlOf("GET (xx0)").variable, Variable::kXXO);
  EXPECT_EQ(controlOf("Set (ddi, PI)").interval, Interval::kDDI);
  EXPECT_EQ(controlOf("TERMINATE").kind, ControlKind::kTerminate);
  EXPECT_EQ(controlOf("Cancel").kind, ControlKind::kCancel);
}

TEST_F(CommandParserTest, SkipsCommentsBlankCommandsAndSeparators) {
  std::vector<ParsedCommand> commands = parseOk(
      "# a plan\n"
      "\n"
      ";;  ; \n"
      "gostraight in 1 # fast\n"
      "  get (SS);;get (DD) ; # two gets\r\n"
      "\t cancel;\n"
      "# end\n");
  ASSERT_EQ(commands.size(), 4u);
  EXPECT_EQ(commands[0].location.line, 4);
  EXPECT_EQ(commands[0].location.column, 1);
  EXPECT_EQ(commands[1].location.line, 5);
  EXPECT_EQ(commands[1].location.column, 3);
  EXPECT_EQ(commands[2].location.line, 5);
  EXPECT_EQ(commands[2].location.column, 13);
  EXPECT_EQ(commands[3].location.line, 6);
  EXPECT_EQ(commands[3].location.column, 3);  // columns count bytes: the tab is one
  EXPECT_EQ(std::get<ControlCommand>(commands[2].command).variable, Variable::kDD);
}

TEST_F(CommandParserTest, AcceptsEmptyAndCommentOnlyTexts) {
  EXPECT_TRUE(parseOk("").empty());
  EXPECT_TRUE(parseOk("  \n\n ;; # nothing\n").empty());
}

TEST_F(CommandParserTest, KeepsCommandOrderMixingMotionAndControl) {
  std::vector<ParsedCommand> commands =
      parseOk("gostraight in 1; get (SS); spin in 1; terminate; turn with 1 in 1");
  ASSERT_EQ(commands.size(), 5u);
  EXPECT_TRUE(std::holds_alternative<MotionCommand>(commands[0].command));
  EXPECT_TRUE(std::holds_alternative<ControlCommand>(commands[1].command));
  EXPECT_EQ(std::get<MotionCommand>(commands[2].command).operation, Operation::kSpin);
  EXPECT_EQ(std::get<ControlCommand>(commands[3].command).kind, ControlKind::kTerminate);
  EXPECT_EQ(std::get<MotionCommand>(commands[4].command).operation, Operation::kTurn);
  EXPECT_EQ(commands[4].location.column, 50);
}

// ---------------------------------------------------------------------------------------------
// Terminating conditions and `and stop`.

TEST_F(CommandParserTest, KeepsSeveralUntilsInOrder) {
  MotionCommand go = motionOf(
      "gostraight in 0.3 until SSO = 1 until XX = 2 until speed = 0.1 until STR until CNS "
      "until VL = -0.2");
  ASSERT_EQ(go.until.size(), 6u);
  expectCondition(go.until[0], Variable::kSSO, 1.0);
  expectCondition(go.until[1], Variable::kXX, 2.0);
  EXPECT_EQ(go.until[2].kind, Kind::kSpeed);
  EXPECT_DOUBLE_EQ(go.until[2].value, 0.1);
  EXPECT_EQ(go.until[3].kind, Kind::kStraight);
  EXPECT_EQ(go.until[4].kind, Kind::kConstantSpeed);
  expectCondition(go.until[5], Variable::kVL, -0.2);
}

TEST_F(CommandParserTest, AcceptsAndStopOnTheVariablesTheOperationMoves) {
  MotionCommand go = motionOf("gostraight in 0.4 until SSO = 1.5 and stop");
  EXPECT_TRUE(go.stop);
  expectCondition(go.until[0], Variable::kSSO, 1.5);
  EXPECT_TRUE(motionOf("gostraight in 0.4 until SS = 1.5 and stop").stop);
  EXPECT_TRUE(motionOf("spin in 0.2 until DDO = 90deg and stop").stop);
  EXPECT_TRUE(motionOf("spin in 0.2 until DD = 1 and stop").stop);
  EXPECT_TRUE(motionOf("turn with 1 in 0.2 until DDO = 1 and stop").stop);
  EXPECT_TRUE(motionOf("turn with 1 in 0.2 until SSO = 1 and stop").stop);
  EXPECT_FALSE(motionOf("gostraight in 0.4 until SSO = 1.5").stop);
}

TEST_F(CommandParserTest, RejectsAndStopWithTwoUntils) {
  ParseError error = errorOf("gostraight in 0.3 until SSO = 1 until SSO = 2 and stop");
  expectAt(error, 1, 47);
  EXPECT_EQ(error.offending, "and stop");
  expectContains(error.message(),
                 "'and stop' needs exactly one 'until' on SS/SSO or DD/DDO, got 2");
}

TEST_F(CommandParserTest, RejectsAndStopWithoutUntil) {
  ParseError error = errorOf("gostraight in 0.3 and stop");
  expectAt(error, 1, 19);
  expectContains(error.message(), "exactly one 'until'");
  expectContains(error.message(), "got 0");
}

TEST_F(CommandParserTest, RejectsAndStopOnAVariableTheOperationDoesNotMove) {
  ParseError straight = errorOf("gostraight in 0.3 until DDO = 1 and stop");
  expectAt(straight, 1, 33);
  expectContains(straight.message(), "'and stop' on gostraight needs its 'until' on SS or SSO");
  expectContains(straight.message(), "got DDO");
  ParseError spin = errorOf("spin in 0.3 until SSO = 1 and stop");
  expectContains(spin.message(), "'and stop' on spin needs its 'until' on DD or DDO, got SSO");
  ParseError turn = errorOf("turn with 1 in 0.3 until XX = 1 and stop");
  expectContains(turn.message(), "SS, SSO, DD or DDO, got XX");
  ParseError str = errorOf("gostraight in 0.3 until STR and stop");
  expectContains(str.message(), "got STR");
  ParseError speed = errorOf("gostraight in 0.3 until speed = 0 and stop");
  expectContains(speed.message(), "got speed = 0");
}

TEST_F(CommandParserTest, RejectsAndStopBeforeUntil) {
  ParseError error = errorOf("gostraight in 0.3 and stop until SSO = 1");
  expectAt(error, 1, 28);
  EXPECT_EQ(error.offending, "until");
  expectContains(error.message(), "'and stop' must come after the last 'until'");
}

TEST_F(CommandParserTest, RejectsAndWithoutStop) {
  ParseError error = errorOf("gostraight in 0.3 until SSO = 1 and");
  expectAt(error, 1, 36);
  EXPECT_EQ(error.message(), "1:36: unexpected: got end of text, expected 'stop'");
}

// ---------------------------------------------------------------------------------------------
// Errors (doc/contract.md 3.1): line:column of the offending token, the offending text, what was
// expected.

TEST_F(CommandParserTest, FormatsErrorMessagesExactly) {
  EXPECT_EQ(errorOf("spin in 1 until DDO = 5 cm").message(),
            "1:25: DDO expects an angle: got 'cm', expected an angle unit (rad, deg)");
  EXPECT_EQ(errorOf("get (SS)\ngostrait in 1").message(),
            "2:1: unknown command: got 'gostrait', expected a command (gostraight, turn, spin, "
            "get, update, set, reset, terminate or cancel)");
  EXPECT_EQ(errorOf("turn with 0 in 1").message(),
            "1:11: turn radius must not be 0 (a spin pivots on the centre): got '0', expected a "
            "non-zero radius");
  EXPECT_EQ(errorOf("gostraight 0.3").message(),
            "1:12: unexpected: got '0.3', expected 'in' and a speed");
}

TEST_F(CommandParserTest, ReportsSyntaxErrorsWithLocation) {
  ParseError missing_in = errorOf("cancel\n  gostraight 0.3");
  expectAt(missing_in, 2, 14);
  EXPECT_EQ(missing_in.offending, "0.3");
  expectContains(missing_in.expected, "'in'");

  ParseError missing_with = errorOf("turn in 1");
  expectAt(missing_with, 1, 6);
  expectContains(missing_with.expected, "'with'");

  ParseError missing_paren = errorOf("get (SS");
  expectAt(missing_paren, 1, 8);
  EXPECT_EQ(missing_paren.offending, "end of text");
  EXPECT_EQ(missing_paren.expected, "')'");

  ParseError missing_comma = errorOf("update (XX 1)");
  expectAt(missing_comma, 1, 12);
  EXPECT_EQ(missing_comma.expected, "','");

  ParseError missing_value = errorOf("gostraight in until SSO = 1");
  expectAt(missing_value, 1, 15);
  expectContains(missing_value.message(), "'in' needs a value: got 'until'");

  ParseError missing_equals = errorOf("gostraight in 1 until SSO 1");
  expectAt(missing_equals, 1, 27);
  expectContains(missing_equals.expected, "'='");

  ParseError trailing = errorOf("terminate now");
  expectAt(trailing, 1, 11);
  EXPECT_EQ(trailing.offending, "now");

  ParseError newline_inside = errorOf("update (XX,\n 1)");
  expectAt(newline_inside, 1, 12);
  EXPECT_EQ(newline_inside.offending, "end of line");
  expectContains(newline_inside.message(), "got end of line");

  ParseError missing_operator = errorOf("gostraight in 2 3");
  expectAt(missing_operator, 1, 17);
  expectContains(missing_operator.message(), "missing operator");

  ParseError unbalanced = errorOf("gostraight in (1 + 2");
  expectAt(unbalanced, 1, 21);
  expectContains(unbalanced.expected, "')'");

  ParseError after_until = errorOf("gostraight in 1 until SSO = 1 untl XX = 1");
  expectAt(after_until, 1, 31);
  expectContains(after_until.expected, "'until', 'and stop'");
}

TEST_F(CommandParserTest, ReportsBadCharactersAndNumbers) {
  ParseError character = errorOf("gostraight in 1 @");
  expectAt(character, 1, 17);
  EXPECT_EQ(character.offending, "@");
  expectContains(character.message(), "unexpected character");

  ParseError non_ascii = errorOf("spin in 1 until DDO = 90\xc2\xb0");
  expectAt(non_ascii, 1, 25);
  EXPECT_EQ(non_ascii.offending, "\\xc2");

  ParseError malformed = errorOf("gostraight in 1.5.3");
  expectAt(malformed, 1, 15);
  EXPECT_EQ(malformed.offending, "1.5.3");
  expectContains(malformed.message(), "malformed number");

  ParseError huge = errorOf("gostraight in 1e400");
  expectAt(huge, 1, 15);
  expectContains(huge.message(), "number too large");
}

TEST_F(CommandParserTest, ReportsUnknownCommandsAndVariables) {
  ParseError command = errorOf("cancel; halt");
  expectAt(command, 1, 9);
  EXPECT_EQ(command.offending, "halt");
  expectContains(command.message(), "unknown command");

  ParseError get = errorOf("get (QQ)");
  expectAt(get, 1, 6);
  EXPECT_EQ(get.offending, "QQ");
  expectContains(get.message(), "unknown variable");
  expectContains(get.expected, "XXO");

  ParseError until = errorOf("gostraight in 1 until ZZ = 1");
  expectAt(until, 1, 23);
  expectContains(until.message(), "unknown variable: got 'ZZ'");
  expectContains(until.expected, "'STR' or 'CNS'");

  ParseError interval = errorOf("set (XXI, 1)");
  expectAt(interval, 1, 6);
  expectContains(interval.message(), "unknown interval");
  expectContains(interval.expected, "SSI or DDI");

  // SSI is an interval, not a leg status variable.
  expectAt(errorOf("get (SSI)"), 1, 6);
  // STR and CNS are conditions, not variables.
  expectAt(errorOf("get (STR)"), 1, 6);
}

TEST_F(CommandParserTest, RejectsUpdateOfOffsetsAndSpeeds) {
  ParseError offset = errorOf("update (XXO, 1)");
  expectAt(offset, 1, 9);
  EXPECT_EQ(offset.offending, "XXO");
  expectContains(offset.message(), "update writes only XX, YY, DD or SS, got XXO");
  expectContains(errorOf("update (VR, 0)").message(), "got VR");
  expectContains(errorOf("update (SS0, 0)").message(), "got SSO");
}

TEST_F(CommandParserTest, RejectsUnitOfTheWrongKind) {
  ParseError angle = errorOf("gostraight in 1 until DDO = 5 cm");
  expectAt(angle, 1, 31);
  EXPECT_EQ(angle.offending, "cm");
  EXPECT_EQ(angle.detail, "DDO expects an angle");

  ParseError speed = errorOf("gostraight in 1 m");
  expectAt(speed, 1, 17);
  expectContains(speed.message(), "'in' expects a speed: got 'm', expected a speed unit");

  ParseError radius = errorOf("turn with 90deg in 1");
  expectAt(radius, 1, 13);
  expectContains(radius.message(), "'turn with' expects a length: got 'deg'");

  ParseError update = errorOf("update (DD, 1 m)");
  expectContains(update.message(), "DD expects an angle: got 'm'");
  ParseError set = errorOf("set (SSI, 10 deg)");
  expectContains(set.message(), "SSI expects a length: got 'deg'");
  ParseError wheel = errorOf("gostraight in 1 until VL = 1 cm");
  expectContains(wheel.message(), "VL expects a speed: got 'cm'");
  ParseError until_speed = errorOf("gostraight in 1 until speed = 1 rad");
  expectContains(until_speed.message(), "expects a speed: got 'rad'");

  // Spin's speed is the right wheel's (paper 2.2.1): an angular speed is not accepted.
  ParseError angular = errorOf("spin in 30 deg/s");
  expectAt(angular, 1, 12);
  EXPECT_EQ(angular.offending, "deg/s");
  ParseError spaced = errorOf("spin in 30 cm / s until DDO = 1 cm / s");
  expectAt(spaced, 1, 33);
  EXPECT_EQ(spaced.offending, "cm / s");
}

TEST_F(CommandParserTest, RejectsUnknownUnitsAndMisplacedUnits) {
  ParseError km = errorOf("gostraight in 0.3 km");
  expectAt(km, 1, 19);
  expectContains(km.message(), "unknown unit: got 'km', expected a speed unit (m/s, cm/s, mm/s)");

  ParseError seconds = errorOf("gostraight in 5 s");
  expectContains(seconds.message(), "unknown unit: got 's'");

  ParseError after_paren = errorOf("gostraight in (1 + 2) cm/s");
  expectAt(after_paren, 1, 23);
  expectContains(after_paren.message(), "a unit may only follow a number");

  ParseError twice = errorOf("turn with 1 m m in 1");
  expectAt(twice, 1, 15);

  // A misspelt keyword right after a number is read as a unit; the message names both.
  ParseError typo = errorOf("gostraight in 1 until SSO = 1 untl XX = 1");
  expectAt(typo, 1, 31);
  EXPECT_EQ(typo.message(),
            "1:31: unknown unit: got 'untl', expected a length unit (m, cm, mm), an operator, "
            "'until', 'and stop', ';' or end of line");
}

TEST_F(CommandParserTest, RejectsProductsAndQuotientsOfUnits) {
  ParseError product = errorOf("turn with 1 m * 2 cm in 1");
  expectAt(product, 1, 15);
  expectContains(product.message(), "cannot multiply two values that both carry a unit");
  ParseError quotient = errorOf("turn with 1 m / 2 cm in 1");
  expectAt(quotient, 1, 15);
  expectContains(quotient.message(), "cannot divide by a value that carries a unit");
  // A unit belongs to the number before it: 1/2 deg is 1 / (2 deg), which is refused.
  expectAt(errorOf("spin in 1 until DDO = 1/2 deg"), 1, 24);
}

TEST_F(CommandParserTest, RejectsNonFiniteValues) {
  ParseError division = errorOf("gostraight in 1/0");
  expectAt(division, 1, 15);
  EXPECT_EQ(division.offending, "1/0");
  EXPECT_EQ(division.message(),
            "1:15: value is not finite (division by zero): got '1/0', expected a finite value");

  ParseError nan = errorOf("get (SS)\nspin in 1 until DDO = 0 deg/0");
  expectAt(nan, 2, 23);
  EXPECT_EQ(nan.offending, "0 deg/0");

  ParseError back_to_finite = errorOf("update (XX, 1/(1/0))");
  expectAt(back_to_finite, 1, 13);
  expectContains(back_to_finite.message(), "division by zero");

  ParseError overflow = errorOf("set (SSI, 1e200 * 1e200)");
  expectAt(overflow, 1, 11);
  expectContains(overflow.message(), "value is not finite (overflow)");

  // The words nan and inf are not numbers of the language.
  expectAt(errorOf("gostraight in inf"), 1, 15);
  expectAt(errorOf("gostraight in nan"), 1, 15);
}

TEST_F(CommandParserTest, RejectsTurnWithZeroRadius) {
  ParseError zero = errorOf("gostraight in 1\nturn with 0 in 0.3 until DDO = 1");
  expectAt(zero, 2, 11);
  EXPECT_EQ(zero.offending, "0");
  expectContains(zero.message(), "turn radius must not be 0");

  ParseError computed = errorOf("turn with 1 m - 100 cm in 0.3");
  expectAt(computed, 1, 11);
  EXPECT_EQ(computed.offending, "1 m - 100 cm");
}

TEST_F(CommandParserTest, RejectsIntervalsNotAboveZero) {
  ParseError zero = errorOf("set (SSI, 0)");
  expectAt(zero, 1, 11);
  EXPECT_EQ(zero.offending, "0");
  expectContains(zero.message(), "set (SSI): the interval must be finite and > 0, got 0");

  ParseError negative = errorOf("set (DD, -1 deg)");
  expectAt(negative, 1, 10);
  EXPECT_EQ(negative.offending, "-1 deg");
  expectContains(negative.message(), "set (DDI)");
  expectContains(negative.expected, "> 0");

  EXPECT_DOUBLE_EQ(controlOf("set (SSI, 1e-3)").value, 0.001);
}

TEST_F(CommandParserTest, RejectsTheWholeTextOnAnyError) {
  ParseResult result = parseCommandSequence("gostraight in 1; get (SS); cancel\nbogus");
  EXPECT_FALSE(result.ok());
  EXPECT_TRUE(result.commands.empty());
  ASSERT_TRUE(result.error.has_value());
  EXPECT_EQ(result.error->location.line, 2);
  EXPECT_EQ(result.error->location.column, 1);
}

TEST_F(CommandParserTest, ReportsTheFirstErrorInTheText) {
  ParseError error = errorOf("update (XXO, 1/0); get (QQ)");
  expectAt(error, 1, 9);
  EXPECT_EQ(error.offending, "XXO");
}

TEST_F(CommandParserTest, RejectsTextLongerThan64KiB) {
  // Exactly the limit: accepted.
  std::string text;
  while (text.size() + 7 <= kMaxCommandTextBytes) text += "cancel\n";
  text += std::string(kMaxCommandTextBytes - text.size(), ' ');
  ASSERT_EQ(text.size(), 65536u);
  EXPECT_EQ(parseOk(text).size(), 9362u);  // 65536 / 7

  text += "\n";
  ParseError error = errorOf(text);
  expectContains(error.message(), "text too long");
  expectContains(error.message(), "65537 bytes");
  expectContains(error.message(), "expected at most 65536 bytes");
  expectAt(error, 9363, 3);  // the first byte beyond the limit
}

TEST_F(CommandParserTest, LimitsNestingDepth) {
  auto nested = [](int depth) {
    return "gostraight in " + std::string(depth, '(') + "1" + std::string(depth, ')');
  };
  EXPECT_DOUBLE_EQ(speedOf(std::string(64, '(') + "1" + std::string(64, ')')), 1.0);
  ParseError deep = errorOf(nested(65));
  expectAt(deep, 1, 15 + 64);
  expectContains(deep.message(), "value nested too deeply");
  // Far deeper than any stack would survive unchecked.
  expectContains(errorOf(nested(30000)).message(), "nested too deeply");
  expectContains(errorOf("gostraight in " + std::string(60000, '-') + "1").message(),
                 "nested too deeply");
  EXPECT_DOUBLE_EQ(speedOf(std::string(64, '-') + "1"), 1.0);
}

TEST_F(CommandParserTest, NeverCrashesOnRandomBytes) {
  std::mt19937 random(12345);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_int_distribution<int> length(0, 200);
  for (int i = 0; i < 3000; ++i) {
    std::string text(length(random), '\0');
    for (char& c : text) c = static_cast<char>(byte(random));
    ParseResult result = parseCommandSequence(text);
    if (!result.ok()) {
      EXPECT_TRUE(result.commands.empty());
      EXPECT_GE(result.error->location.line, 1);
      EXPECT_GE(result.error->location.column, 1);
      EXPECT_FALSE(result.error->message().empty());
    }
  }
}

TEST_F(CommandParserTest, NeverCrashesOnRandomTokenSoup) {
  const std::vector<std::string> words = {
      "gostraight", "turn", "with",   "in",  "spin",  "until",     "and",    "stop", "speed", "STR",
      "CNS",        "get",  "update", "set", "reset", "terminate", "cancel", "SS",   "DDO",   "SSI",
      "XX0",        "VR",   "(",      ")",   ",",     "=",         ";",      "\n",   "+",     "-",
      "*",          "/",    "1",      "0",   "2.5",   "1e308",     "pi",     "deg",  "cm",    "m",
      "s",          "cm/s", "#",      "@",   " ",     "1e-320"};
  std::mt19937 random(7);
  std::uniform_int_distribution<std::size_t> pick(0, words.size() - 1);
  std::uniform_int_distribution<int> length(0, 30);
  int accepted = 0;
  for (int i = 0; i < 20000; ++i) {
    std::string text;
    const int n = length(random);
    for (int k = 0; k < n; ++k) text += words[pick(random)] + (k % 3 ? " " : "");
    ParseResult result = parseCommandSequence(text);
    if (!result.ok()) {
      EXPECT_TRUE(result.commands.empty()) << text;
      continue;
    }
    ++accepted;
    // Whatever is accepted is valid and its text form parses back to the same command.
    for (const ParsedCommand& parsed : result.commands) {
      if (const auto* motion = std::get_if<MotionCommand>(&parsed.command)) {
        EXPECT_FALSE(validateMotionCommand(*motion).has_value()) << text;
        ParseResult again = parseCommandSequence(motion->describe());
        ASSERT_TRUE(again.ok()) << motion->describe() << ": " << again.error->message();
        const auto& back = std::get<MotionCommand>(again.commands.at(0).command);
        EXPECT_EQ(back.describe(), motion->describe());
        EXPECT_EQ(back.speed, motion->speed);
        EXPECT_EQ(back.radius, motion->radius);
      } else {
        const auto& control = std::get<ControlCommand>(parsed.command);
        EXPECT_FALSE(validateControlCommand(control).has_value()) << text;
        ParseResult again = parseCommandSequence(control.describe());
        ASSERT_TRUE(again.ok()) << control.describe() << ": " << again.error->message();
        EXPECT_EQ(std::get<ControlCommand>(again.commands.at(0).command).value, control.value);
      }
    }
  }
  EXPECT_GT(accepted, 0);
}

// ---------------------------------------------------------------------------------------------
// Text forms and checks of motion_command.h.

class MotionCommandTest : public ::testing::Test {};

TEST_F(MotionCommandTest, NamesOperations) {
  EXPECT_STREQ(operationName(Operation::kGoStraight), "gostraight");
  EXPECT_STREQ(operationName(Operation::kTurn), "turn");
  EXPECT_STREQ(operationName(Operation::kSpin), "spin");
}

TEST_F(MotionCommandTest, DescribesConditions) {
  TerminatingCondition c;
  c.kind = Kind::kVariable;
  c.variable = Variable::kSSO;
  c.value = 1.5;
  EXPECT_EQ(c.describe(), "SSO = 1.5");
  c.kind = Kind::kSpeed;
  c.value = 0.0;
  EXPECT_EQ(c.describe(), "speed = 0");
  c.kind = Kind::kStraight;
  EXPECT_EQ(c.describe(), "STR");
  c.kind = Kind::kConstantSpeed;
  EXPECT_EQ(c.describe(), "CNS");
}

TEST_F(MotionCommandTest, DescribesCommandsAtFullPrecision) {
  MotionCommand turn;
  turn.operation = Operation::kTurn;
  turn.radius = 0.5;
  turn.speed = 0.3;
  TerminatingCondition c;
  c.variable = Variable::kDDO;
  c.value = 0.7853981633974483;
  turn.until.push_back(c);
  turn.stop = true;
  turn.tag = "not part of the text";
  EXPECT_EQ(turn.describe(), "turn with 0.5 in 0.3 until DDO = 0.7853981633974483 and stop");

  MotionCommand go;
  go.speed = -0.1;
  EXPECT_EQ(go.describe(), "gostraight in -0.1");
  MotionCommand spin;
  spin.operation = Operation::kSpin;
  spin.speed = 1e-5;
  TerminatingCondition str;
  str.kind = Kind::kStraight;
  spin.until = {str, str};
  EXPECT_EQ(spin.describe(), "spin in 1e-05 until STR until STR");
}

TEST_F(MotionCommandTest, DescribedTextParsesBackToTheSameCommand) {
  MotionCommand turn;
  turn.operation = Operation::kTurn;
  turn.radius = -1.0 / 3.0;
  turn.speed = 0.1 + 0.2;
  TerminatingCondition a;
  a.variable = Variable::kDDO;
  a.value = -2.0 / 7.0;
  TerminatingCondition b;
  b.kind = Kind::kSpeed;
  b.value = 1e-300;
  turn.until = {a, b};
  ParseResult result = parseCommandSequence(turn.describe());
  ASSERT_TRUE(result.ok()) << result.error->message();
  const auto& back = std::get<MotionCommand>(result.commands.at(0).command);
  EXPECT_EQ(back.operation, Operation::kTurn);
  EXPECT_EQ(back.radius, turn.radius);  // exact, not approximate
  EXPECT_EQ(back.speed, turn.speed);
  ASSERT_EQ(back.until.size(), 2u);
  EXPECT_EQ(back.until[0].value, a.value);
  EXPECT_EQ(back.until[1].kind, Kind::kSpeed);
  EXPECT_EQ(back.until[1].value, 1e-300);
}

TEST_F(MotionCommandTest, DescribesControlCommands) {
  ControlCommand c;
  c.kind = ControlKind::kGet;
  c.variable = Variable::kXXO;
  EXPECT_EQ(c.describe(), "get (XXO)");
  c.kind = ControlKind::kUpdate;
  c.variable = Variable::kXX;
  c.value = 0.0;
  EXPECT_EQ(c.describe(), "update (XX, 0)");
  c.kind = ControlKind::kSet;
  c.interval = Interval::kSSI;
  c.value = 0.1;
  EXPECT_EQ(c.describe(), "set (SSI, 0.1)");
  c.kind = ControlKind::kReset;
  c.interval = Interval::kDDI;
  EXPECT_EQ(c.describe(), "reset (DDI)");
  c.kind = ControlKind::kTerminate;
  EXPECT_EQ(c.describe(), "terminate");
  c.kind = ControlKind::kCancel;
  EXPECT_EQ(c.describe(), "cancel");
}

TEST_F(MotionCommandTest, ValidatesMotionCommands) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  MotionCommand ok;
  ok.speed = 0.3;
  EXPECT_FALSE(validateMotionCommand(ok).has_value());

  MotionCommand bad = ok;
  bad.speed = nan;
  EXPECT_EQ(validateMotionCommand(bad).value_or(""), "speed must be finite, got nan");
  bad = ok;
  bad.radius = 0.5;  // gostraight
  EXPECT_EQ(validateMotionCommand(bad).value_or(""),
            "radius is only meaningful for turn, got 0.5 for gostraight");
  bad.operation = Operation::kTurn;
  EXPECT_FALSE(validateMotionCommand(bad).has_value());
  bad.radius = 0.0;
  EXPECT_EQ(validateMotionCommand(bad).value_or(""),
            "turn radius must not be 0 (a spin pivots on the centre)");
  bad.radius = -inf;
  EXPECT_EQ(validateMotionCommand(bad).value_or(""), "turn radius must be finite, got -inf");

  bad = ok;
  TerminatingCondition c;
  c.variable = Variable::kXX;
  c.value = inf;
  bad.until = {c};
  EXPECT_EQ(validateMotionCommand(bad).value_or(""), "'until XX = inf': the target must be finite");
  auto issue = checkMotionCommand(bad);
  ASSERT_TRUE(issue.has_value());
  EXPECT_EQ(issue->part, CommandIssue::Part::kCondition);
  EXPECT_EQ(issue->condition, 0u);
}

TEST_F(MotionCommandTest, ValidatesAndStop) {
  MotionCommand go;
  go.speed = 0.4;
  go.stop = true;
  EXPECT_EQ(validateMotionCommand(go).value_or(""),
            "'and stop' needs exactly one 'until' on SS/SSO or DD/DDO, got 0");
  TerminatingCondition sso;
  sso.variable = Variable::kSSO;
  sso.value = 1.5;
  go.until = {sso};
  EXPECT_FALSE(validateMotionCommand(go).has_value());
  go.until = {sso, sso};
  EXPECT_EQ(validateMotionCommand(go).value_or(""),
            "'and stop' needs exactly one 'until' on SS/SSO or DD/DDO, got 2");
  EXPECT_EQ(checkMotionCommand(go)->part, CommandIssue::Part::kStop);

  TerminatingCondition ddo;
  ddo.variable = Variable::kDDO;
  go.until = {ddo};
  EXPECT_EQ(validateMotionCommand(go).value_or(""),
            "'and stop' on gostraight needs its 'until' on SS or SSO, got DDO");
  go.operation = Operation::kSpin;
  EXPECT_FALSE(validateMotionCommand(go).has_value());
  go.until = {sso};
  EXPECT_EQ(validateMotionCommand(go).value_or(""),
            "'and stop' on spin needs its 'until' on DD or DDO, got SSO");
  go.operation = Operation::kTurn;
  go.radius = 1.0;
  EXPECT_FALSE(validateMotionCommand(go).has_value());
  go.until = {ddo};
  EXPECT_FALSE(validateMotionCommand(go).has_value());
}

TEST_F(MotionCommandTest, ValidatesControlCommands) {
  ControlCommand update;
  update.kind = ControlKind::kUpdate;
  update.variable = Variable::kDD;
  update.value = -3.0;
  EXPECT_FALSE(validateControlCommand(update).has_value());
  update.value = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(validateControlCommand(update).value_or(""),
            "update (DD): the value must be finite, got nan");
  update.variable = Variable::kVL;
  update.value = 0.0;
  EXPECT_EQ(validateControlCommand(update).value_or(""),
            "update writes only XX, YY, DD or SS, got VL");
  EXPECT_EQ(checkControlCommand(update)->part, CommandIssue::Part::kVariable);

  ControlCommand set;
  set.kind = ControlKind::kSet;
  set.interval = Interval::kDDI;
  set.value = 0.1;
  EXPECT_FALSE(validateControlCommand(set).has_value());
  set.value = 0.0;
  EXPECT_EQ(validateControlCommand(set).value_or(""),
            "set (DDI): the interval must be finite and > 0, got 0");
  set.value = -1.0;
  EXPECT_TRUE(validateControlCommand(set).has_value());
  set.value = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(validateControlCommand(set).has_value());
  EXPECT_EQ(checkControlCommand(set)->part, CommandIssue::Part::kValue);

  ControlCommand get;
  get.kind = ControlKind::kGet;
  get.variable = Variable::kVR;
  EXPECT_FALSE(validateControlCommand(get).has_value());
  ControlCommand reset;
  reset.kind = ControlKind::kReset;
  EXPECT_FALSE(validateControlCommand(reset).has_value());
  ControlCommand terminate;
  terminate.kind = ControlKind::kTerminate;
  EXPECT_FALSE(validateControlCommand(terminate).has_value());
}

}  // namespace
}  // namespace core
}  // namespace yamabico_leg
