// The logic of leg_teleop (src/tools/teleop_keymap.h): keys, speed steps, hold detection and the
// publishing schedule. Times are chosen exactly representable in binary (multiples of 1/20 s,
// periods of 0.25 s) so that the boundaries are tested exactly.
#include "teleop_keymap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

namespace yamabico_leg {
namespace tools {
namespace {

using Kind = KeyAction::Kind;

TeleopSettings ExactSettings() {
  TeleopSettings settings;
  settings.speed = 0.2;
  settings.turn = 1.0;
  settings.max_speed = 1.0;
  settings.max_turn = 2.0;
  settings.key_timeout = 0.5;
  settings.rate = 4.0;  // period 0.25 s
  return settings;
}

// Feeds a whole string to a decoder, returns the keys it produced.
std::string Decode(const std::string& bytes) {
  KeyDecoder decoder;
  std::string keys;
  for (char byte : bytes) {
    if (auto key = decoder.Feed(byte)) keys += *key;
  }
  return keys;
}

TEST(TeleopKeymap, MotionKeysInTheTeleopTwistKeyboardLayout) {
  const std::vector<std::pair<char, std::pair<int, int>>> expected = {
      {'i', {1, 0}}, {',', {-1, 0}}, {'j', {0, 1}},   {'l', {0, -1}},
      {'u', {1, 1}}, {'o', {1, -1}}, {'m', {-1, -1}}, {'.', {-1, 1}}};
  for (const auto& [key, signs] : expected) {
    const KeyAction action = ActionOfKey(key);
    EXPECT_EQ(action.kind, Kind::kMove) << key;
    EXPECT_EQ(action.linear_sign, signs.first) << key;
    EXPECT_EQ(action.angular_sign, signs.second) << key;
  }
}

TEST(TeleopKeymap, StopQuitScaleAndUnknownKeys) {
  EXPECT_EQ(ActionOfKey('k').kind, Kind::kStop);
  EXPECT_EQ(ActionOfKey(' ').kind, Kind::kStop);
  EXPECT_EQ(ActionOfKey(0x03).kind, Kind::kQuit);  // Ctrl-C in raw mode
  EXPECT_EQ(ActionOfKey('p').kind, Kind::kNone);
  EXPECT_EQ(ActionOfKey('I').kind, Kind::kNone);
  const std::vector<std::pair<char, std::pair<double, double>>> scales = {
      {'q', {1.1, 1.1}}, {'z', {0.9, 0.9}}, {'w', {1.1, 1.0}},
      {'x', {0.9, 1.0}}, {'e', {1.0, 1.1}}, {'c', {1.0, 0.9}}};
  for (const auto& [key, factors] : scales) {
    const KeyAction action = ActionOfKey(key);
    EXPECT_EQ(action.kind, Kind::kScale) << key;
    EXPECT_DOUBLE_EQ(action.speed_factor, factors.first) << key;
    EXPECT_DOUBLE_EQ(action.turn_factor, factors.second) << key;
  }
}

TEST(TeleopKeymap, HelpTextNamesEveryKey) {
  const std::string help = TeleopHelpText();
  for (const char* word :
       {"u    i    o", "j    k    l", "m    ,    .", "q/z", "w/x", "e/c", "space", "Ctrl-C"}) {
    EXPECT_NE(help.find(word), std::string::npos) << word;
  }
}

TEST(KeyDecoder, ArrowKeysBecomeTheMotionKeys) {
  EXPECT_EQ(Decode("\x1b[A\x1b[B\x1b[C\x1b[D"), "i,lj");
  EXPECT_EQ(Decode("\x1bOA\x1bOB\x1bOC\x1bOD"), "i,lj");  // application cursor mode
  EXPECT_EQ(Decode("\x1b[1;5C"), "l");                    // Ctrl-Right: parameters skipped
}

TEST(KeyDecoder, PlainKeysPassOtherSequencesAreSwallowed) {
  EXPECT_EQ(Decode("ik, q"), "ik, q");
  EXPECT_EQ(Decode("\x1b[15~i"), "i");  // F5, then i
  EXPECT_EQ(Decode("\x1bk"), "k");      // a lone Escape, then k
  EXPECT_EQ(Decode("\x1b[Ai\x1b[A"), "iii");
}

TEST(TeleopSettings, Validation) {
  EXPECT_EQ(ValidateTeleopSettings(TeleopSettings{}), "");
  EXPECT_EQ(ValidateTeleopSettings(ExactSettings()), "");
  auto with = [](auto change) {
    TeleopSettings settings;
    change(settings);
    return ValidateTeleopSettings(settings);
  };
  EXPECT_NE(with([](TeleopSettings& s) { s.speed = 1.5; }).find("~speed"), std::string::npos);
  EXPECT_NE(with([](TeleopSettings& s) { s.speed = 0.0; }).find("~speed"), std::string::npos);
  EXPECT_NE(with([](TeleopSettings& s) { s.turn = 3.0; }).find("~turn"), std::string::npos);
  EXPECT_NE(with([](TeleopSettings& s) { s.max_speed = -1.0; }).find("~max_speed"),
            std::string::npos);
  EXPECT_NE(with([](TeleopSettings& s) { s.max_turn = NAN; }).find("~max_turn"), std::string::npos);
  EXPECT_NE(with([](TeleopSettings& s) { s.key_timeout = 0.0; }).find("~key_timeout"),
            std::string::npos);
  EXPECT_NE(with([](TeleopSettings& s) { s.rate = INFINITY; }).find("~rate"), std::string::npos);
}

TEST(TeleopController, SpeedStepsAreTenPercentAndBounded) {
  TeleopSettings settings = ExactSettings();
  settings.max_speed = 0.25;
  settings.max_turn = 1.2;
  TeleopController controller(settings);
  controller.Press('q', 0.0);  // 0.2 * 1.1 = 0.22, 1.0 * 1.1 = 1.1
  EXPECT_NEAR(controller.speed(), 0.22, 1e-12);
  EXPECT_NEAR(controller.turn(), 1.1, 1e-12);
  controller.Press('q', 0.0);  // 0.242, 1.21 -> bounded to 1.2
  EXPECT_NEAR(controller.speed(), 0.242, 1e-12);
  EXPECT_DOUBLE_EQ(controller.turn(), 1.2);
  controller.Press('q', 0.0);  // 0.2662 -> bounded to 0.25
  EXPECT_DOUBLE_EQ(controller.speed(), 0.25);
  controller.Press('z', 0.0);  // 0.225, 1.08
  EXPECT_NEAR(controller.speed(), 0.225, 1e-12);
  EXPECT_NEAR(controller.turn(), 1.08, 1e-12);
  controller.Press('x', 0.0);  // linear only: 0.2025
  EXPECT_NEAR(controller.speed(), 0.2025, 1e-12);
  EXPECT_NEAR(controller.turn(), 1.08, 1e-12);
  controller.Press('c', 0.0);  // angular only: 0.972
  EXPECT_NEAR(controller.speed(), 0.2025, 1e-12);
  EXPECT_NEAR(controller.turn(), 0.972, 1e-12);
  controller.Press('w', 0.0);  // 0.22275
  controller.Press('e', 0.0);  // 1.0692
  EXPECT_NEAR(controller.speed(), 0.22275, 1e-12);
  EXPECT_NEAR(controller.turn(), 1.0692, 1e-12);
}

TEST(TeleopController, TenStepsDownFromTheDefaults) {
  TeleopController controller(TeleopSettings{});
  for (int i = 0; i < 10; ++i) controller.Press('z', 0.0);
  // 0.9^10 = 0.3486784401
  EXPECT_NEAR(controller.speed(), 0.2 * 0.3486784401, 1e-12);
  EXPECT_NEAR(controller.turn(), 0.3486784401, 1e-12);
}

TEST(TeleopController, HeldUntilExactlyKeyTimeoutAfterTheLastRepeat) {
  TeleopController controller(ExactSettings());  // key_timeout 0.5
  EXPECT_FALSE(controller.Held(0.0));
  controller.Press('i', 2.0);
  EXPECT_TRUE(controller.Held(2.0));
  EXPECT_TRUE(controller.Held(2.4999));
  EXPECT_FALSE(controller.Held(2.5));
  controller.Press('i', 2.25);  // a repeat extends the hold
  EXPECT_TRUE(controller.Held(2.5));
  EXPECT_TRUE(controller.Held(2.7));
  EXPECT_FALSE(controller.Held(2.75));
}

// Holds 'i' with repeats every 0.05 s from 0 to 1.0 s and polls Due every 0.05 s up to 2 s.
TEST(TeleopController, PublishesAtRateWhileHeldThenOneZero) {
  TeleopController controller(ExactSettings());  // rate 4 Hz, key_timeout 0.5 s
  std::vector<std::pair<double, Velocity>> sent;
  for (int k = 0; k <= 40; ++k) {
    const double now = k / 20.0;
    if (k <= 20) controller.Press('i', now);
    if (auto velocity = controller.Due(now)) sent.emplace_back(now, *velocity);
  }
  // At the press, every 0.25 s while held (the last repeat at 1.0 s holds until 1.5 s), then the
  // zero at 1.5 s.
  const std::vector<std::pair<double, Velocity>> expected = {
      {0.0, {0.2, 0.0}}, {0.25, {0.2, 0.0}}, {0.5, {0.2, 0.0}}, {0.75, {0.2, 0.0}},
      {1.0, {0.2, 0.0}}, {1.25, {0.2, 0.0}}, {1.5, {0.0, 0.0}}};
  EXPECT_EQ(sent, expected);
  EXPECT_FALSE(controller.Held(1.5));
}

// The terminal's first auto-repeat comes after its initial delay (typically 0.5 s): the default
// key_timeout 0.6 s bridges it, so no zero goes out between the press and the first repeat.
TEST(TeleopController, DefaultTimeoutBridgesTheInitialAutoRepeatDelay) {
  TeleopController controller(TeleopSettings{});
  controller.Press('j', 0.0);
  int zeros = 0;
  int turns = 0;
  for (int k = 0; k <= 30; ++k) {
    const double now = k / 20.0;
    if (k >= 10 && k <= 20) controller.Press('j', now);  // repeats from 0.5 s to 1.0 s
    if (auto velocity = controller.Due(now)) {
      if (*velocity == Velocity{}) {
        ++zeros;
        EXPECT_GE(now, 1.6 - 1e-9);  // released 0.6 s after the last repeat
      } else {
        ++turns;
        EXPECT_EQ(*velocity, (Velocity{0.0, 1.0}));
      }
    }
  }
  EXPECT_EQ(zeros, 0);   // 1.5 s: still held until 1.6 s
  EXPECT_GE(turns, 14);  // 10 Hz from 0 to 1.5 s: 16 publications, allowing rounding of 0.1
  // The same press with a 0.5 s timeout would stop at 0.5 s: key_timeout must exceed the delay.
  TeleopSettings short_timeout;
  short_timeout.key_timeout = 0.5;
  TeleopController stutters(short_timeout);
  stutters.Press('j', 0.0);
  ASSERT_TRUE(stutters.Due(0.0).has_value());
  const auto at_delay = stutters.Due(0.5);
  ASSERT_TRUE(at_delay.has_value());
  EXPECT_EQ(*at_delay, Velocity{});
}

TEST(TeleopController, StopKeySendsOneZeroAtOnce) {
  TeleopController controller(ExactSettings());
  controller.Press('u', 0.0);
  EXPECT_EQ(controller.Due(0.0), (Velocity{0.2, 1.0}));
  controller.Press('k', 0.1);
  EXPECT_FALSE(controller.Held(0.1));
  EXPECT_EQ(controller.Due(0.1), Velocity{});
  EXPECT_FALSE(controller.Due(0.1).has_value());
  EXPECT_FALSE(controller.Due(1.0).has_value());  // no second zero at the would-be release
  controller.Press(' ', 2.0);                     // idle: space still sends a zero
  EXPECT_EQ(controller.Due(2.0), Velocity{});
  EXPECT_FALSE(controller.Due(2.1).has_value());
}

TEST(TeleopController, AnotherMotionKeyTakesOverAtOnce) {
  TeleopController controller(ExactSettings());
  controller.Press('i', 0.0);
  EXPECT_EQ(controller.Due(0.0), (Velocity{0.2, 0.0}));
  controller.Press('.', 0.1);  // before the next period: published at once
  EXPECT_EQ(controller.Due(0.1), (Velocity{-0.2, 1.0}));
  EXPECT_FALSE(controller.Due(0.2).has_value());
  EXPECT_EQ(controller.Due(0.35), (Velocity{-0.2, 1.0}));
  EXPECT_EQ(controller.held_key(), '.');
}

TEST(TeleopController, SpeedStepDuringAHoldShowsAtTheNextPublication) {
  TeleopController controller(ExactSettings());
  controller.Press('m', 0.0);
  EXPECT_EQ(controller.Due(0.0), (Velocity{-0.2, -1.0}));
  controller.Press('q', 0.1);  // not a repeat of 'm': the hold still ends at 0.5
  EXPECT_FALSE(controller.Due(0.1).has_value());
  const auto next = controller.Due(0.25);
  ASSERT_TRUE(next.has_value());
  EXPECT_NEAR(next->linear, -0.22, 1e-12);
  EXPECT_NEAR(next->angular, -1.1, 1e-12);
  EXPECT_EQ(controller.Due(0.5), Velocity{});
}

TEST(TeleopController, UnknownKeysDoNotExtendAHold) {
  TeleopController controller(ExactSettings());
  controller.Press('i', 0.0);
  controller.Due(0.0);
  EXPECT_EQ(controller.Press('p', 0.4).kind, Kind::kNone);
  EXPECT_EQ(controller.Due(0.5), Velocity{});
}

TEST(TeleopController, KeepsThePhaseOfTheRateOnLateWakeUps) {
  TeleopSettings settings = ExactSettings();
  settings.key_timeout = 10.0;
  TeleopController controller(settings);
  controller.Press('i', 0.0);
  ASSERT_TRUE(controller.Due(0.0).has_value());
  ASSERT_TRUE(controller.Due(0.3).has_value());    // 0.05 s late
  EXPECT_FALSE(controller.Due(0.45).has_value());  // the next is due at 0.5, not 0.55
  ASSERT_TRUE(controller.Due(0.5).has_value());
  ASSERT_TRUE(controller.Due(1.25).has_value());  // a whole period missed: restart from now
  EXPECT_FALSE(controller.Due(1.45).has_value());
  EXPECT_TRUE(controller.Due(1.5).has_value());
}

TEST(TeleopController, NextWakeUpIsThePublicationOrTheRelease) {
  TeleopSettings settings = ExactSettings();
  settings.key_timeout = 0.375;
  TeleopController controller(settings);
  EXPECT_TRUE(std::isinf(controller.NextWakeUp(0.0)));  // idle: nothing to do
  controller.Press('i', 0.0);
  EXPECT_EQ(controller.NextWakeUp(0.0), 0.0);  // the press is due at once
  controller.Due(0.0);
  EXPECT_EQ(controller.NextWakeUp(0.1), 0.25);  // next publication before the release (0.375)
  controller.Due(0.25);
  EXPECT_EQ(controller.NextWakeUp(0.3), 0.375);  // the release before the publication (0.5)
  EXPECT_EQ(controller.Due(0.375), Velocity{});
  EXPECT_TRUE(std::isinf(controller.NextWakeUp(0.4)));
  controller.Press('k', 1.0);
  EXPECT_EQ(controller.NextWakeUp(1.0), 1.0);  // the stop zero at once
}

TEST(TeleopController, StatusLineShowsStepsAndWhatIsSent) {
  TeleopController controller(ExactSettings());
  EXPECT_EQ(controller.StatusLine(0.0),
            "speed 0.200 m/s (max 1.000)  turn 1.000 rad/s (max 2.000)  idle '-'  cmd_vel "
            "v +0.000 m/s  w +0.000 rad/s");
  controller.Press('w', 0.0);
  controller.Press('o', 0.0);
  controller.Due(0.0);
  EXPECT_EQ(controller.StatusLine(0.1),
            "speed 0.220 m/s (max 1.000)  turn 1.000 rad/s (max 2.000)  held 'o'  cmd_vel "
            "v +0.220 m/s  w -1.000 rad/s");
}

TEST(FitToTerminal, CutsToOneColumnLessThanTheWidth) {
  const std::string line(105, 'x');  // the status line with a held key is ~105 characters
  EXPECT_EQ(FitToTerminal(line, 80), std::string(79, 'x'));
  EXPECT_EQ(FitToTerminal(line, 105), std::string(104, 'x'));  // filling the last column wraps
  EXPECT_EQ(FitToTerminal(line, 106), line);
  EXPECT_EQ(FitToTerminal(line, 0), line);  // unknown width
  EXPECT_EQ(FitToTerminal("", 80), "");
}

}  // namespace
}  // namespace tools
}  // namespace yamabico_leg
