// Leg status names and kinds (paper Table 1, 2.1 (5)), formatNumber, leg parameters and reply
// names. Expected values are written by hand.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "yamabico_leg/core/leg_parameters.h"
#include "yamabico_leg/core/leg_variables.h"
#include "yamabico_leg/core/reply.h"

namespace yamabico_leg {
namespace core {
namespace {

class LegVariablesTest : public ::testing::Test {};

TEST_F(LegVariablesTest, NamesEveryVariableCanonically) {
  EXPECT_STREQ(variableName(Variable::kXX), "XX");
  EXPECT_STREQ(variableName(Variable::kYY), "YY");
  EXPECT_STREQ(variableName(Variable::kDD), "DD");
  EXPECT_STREQ(variableName(Variable::kSS), "SS");
  EXPECT_STREQ(variableName(Variable::kXXO), "XXO");
  EXPECT_STREQ(variableName(Variable::kYYO), "YYO");
  EXPECT_STREQ(variableName(Variable::kDDO), "DDO");
  EXPECT_STREQ(variableName(Variable::kSSO), "SSO");
  EXPECT_STREQ(variableName(Variable::kVR), "VR");
  EXPECT_STREQ(variableName(Variable::kVL), "VL");
  EXPECT_STREQ(intervalName(Interval::kSSI), "SSI");
  EXPECT_STREQ(intervalName(Interval::kDDI), "DDI");
  EXPECT_STREQ(quantityName(Quantity::kLength), "a length");
  EXPECT_STREQ(quantityName(Quantity::kAngle), "an angle");
  EXPECT_STREQ(quantityName(Quantity::kSpeed), "a speed");
}

TEST_F(LegVariablesTest, ReadsVariableNamesCaseInsensitively) {
  EXPECT_EQ(variableFromName("XX"), Variable::kXX);
  EXPECT_EQ(variableFromName("yy"), Variable::kYY);
  EXPECT_EQ(variableFromName("Dd"), Variable::kDD);
  EXPECT_EQ(variableFromName("ss"), Variable::kSS);
  EXPECT_EQ(variableFromName("xxo"), Variable::kXXO);
  EXPECT_EQ(variableFromName("YYo"), Variable::kYYO);
  EXPECT_EQ(variableFromName("DDO"), Variable::kDDO);
  EXPECT_EQ(variableFromName("sSo"), Variable::kSSO);
  EXPECT_EQ(variableFromName("vr"), Variable::kVR);
  EXPECT_EQ(variableFromName("VL"), Variable::kVL);
}

TEST_F(LegVariablesTest, AcceptsPaperDigitZeroSpellings) {
  EXPECT_EQ(variableFromName("XX0"), Variable::kXXO);
  EXPECT_EQ(variableFromName("YY0"), Variable::kYYO);
  EXPECT_EQ(variableFromName("dd0"), Variable::kDDO);
  EXPECT_EQ(variableFromName("SS0"), Variable::kSSO);
}

TEST_F(LegVariablesTest, RejectsUnknownVariableNames) {
  EXPECT_FALSE(variableFromName("").has_value());
  EXPECT_FALSE(variableFromName("X").has_value());
  EXPECT_FALSE(variableFromName("XXX").has_value());
  EXPECT_FALSE(variableFromName("SSI").has_value());  // an interval
  EXPECT_FALSE(variableFromName("STR").has_value());  // a condition
  EXPECT_FALSE(variableFromName("VR0").has_value());
  EXPECT_FALSE(variableFromName("XX ").has_value());
}

TEST_F(LegVariablesTest, ReadsIntervalNamesIncludingPaperSsAndDd) {
  EXPECT_EQ(intervalFromName("SSI"), Interval::kSSI);
  EXPECT_EQ(intervalFromName("ddi"), Interval::kDDI);
  EXPECT_EQ(intervalFromName("SS"), Interval::kSSI);  // "set (SS, 10)"
  EXPECT_EQ(intervalFromName("dd"), Interval::kDDI);  // "reset (DD)"
  EXPECT_FALSE(intervalFromName("XX").has_value());
  EXPECT_FALSE(intervalFromName("SSO").has_value());
  EXPECT_FALSE(intervalFromName("DD1").has_value());
}

TEST_F(LegVariablesTest, OnlyPositionsHeadingAndDistanceAreUpdatable) {
  EXPECT_TRUE(isUpdatable(Variable::kXX));
  EXPECT_TRUE(isUpdatable(Variable::kYY));
  EXPECT_TRUE(isUpdatable(Variable::kDD));
  EXPECT_TRUE(isUpdatable(Variable::kSS));
  EXPECT_FALSE(isUpdatable(Variable::kXXO));
  EXPECT_FALSE(isUpdatable(Variable::kYYO));
  EXPECT_FALSE(isUpdatable(Variable::kDDO));
  EXPECT_FALSE(isUpdatable(Variable::kSSO));
  EXPECT_FALSE(isUpdatable(Variable::kVR));
  EXPECT_FALSE(isUpdatable(Variable::kVL));
}

TEST_F(LegVariablesTest, GivesEachVariableItsQuantity) {
  EXPECT_EQ(quantityOf(Variable::kXX), Quantity::kLength);
  EXPECT_EQ(quantityOf(Variable::kYY), Quantity::kLength);
  EXPECT_EQ(quantityOf(Variable::kSS), Quantity::kLength);
  EXPECT_EQ(quantityOf(Variable::kXXO), Quantity::kLength);
  EXPECT_EQ(quantityOf(Variable::kYYO), Quantity::kLength);
  EXPECT_EQ(quantityOf(Variable::kSSO), Quantity::kLength);
  EXPECT_EQ(quantityOf(Variable::kDD), Quantity::kAngle);
  EXPECT_EQ(quantityOf(Variable::kDDO), Quantity::kAngle);
  EXPECT_EQ(quantityOf(Variable::kVR), Quantity::kSpeed);
  EXPECT_EQ(quantityOf(Variable::kVL), Quantity::kSpeed);
  EXPECT_EQ(quantityOf(Interval::kSSI), Quantity::kLength);
  EXPECT_EQ(quantityOf(Interval::kDDI), Quantity::kAngle);
}

TEST_F(LegVariablesTest, ValueReadsTheNamedField) {
  LegVariables status;
  status.xx = 1;
  status.yy = 2;
  status.dd = 3;
  status.ss = 4;
  status.xxo = 5;
  status.yyo = 6;
  status.ddo = 7;
  status.sso = 8;
  status.vr = 9;
  status.vl = 10;
  EXPECT_EQ(status.value(Variable::kXX), 1.0);
  EXPECT_EQ(status.value(Variable::kYY), 2.0);
  EXPECT_EQ(status.value(Variable::kDD), 3.0);
  EXPECT_EQ(status.value(Variable::kSS), 4.0);
  EXPECT_EQ(status.value(Variable::kXXO), 5.0);
  EXPECT_EQ(status.value(Variable::kYYO), 6.0);
  EXPECT_EQ(status.value(Variable::kDDO), 7.0);
  EXPECT_EQ(status.value(Variable::kSSO), 8.0);
  EXPECT_EQ(status.value(Variable::kVR), 9.0);
  EXPECT_EQ(status.value(Variable::kVL), 10.0);
}

TEST_F(LegVariablesTest, DefaultStatusIsAtRestAtTheOrigin) {
  LegVariables status;
  EXPECT_EQ(status.value(Variable::kXX), 0.0);
  EXPECT_EQ(status.value(Variable::kVL), 0.0);
  EXPECT_TRUE(status.str);
  EXPECT_TRUE(status.cns);
  EXPECT_EQ(status.command_id, 0u);
  EXPECT_EQ(status.queued, 0u);
}

TEST_F(LegVariablesTest, FormatsNumbersShortestThatReadBackExactly) {
  EXPECT_EQ(formatNumber(0.0), "0");
  EXPECT_EQ(formatNumber(-2.0), "-2");
  EXPECT_EQ(formatNumber(0.3), "0.3");
  EXPECT_EQ(formatNumber(0.1 + 0.2), "0.30000000000000004");
  EXPECT_EQ(formatNumber(1.5707963267948966), "1.5707963267948966");
  EXPECT_EQ(formatNumber(1e-05), "1e-05");
  EXPECT_EQ(formatNumber(1e300), "1e+300");
  EXPECT_EQ(formatNumber(123456.0), "123456");
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::quiet_NaN()), "nan");
  EXPECT_EQ(formatNumber(std::numeric_limits<double>::infinity()), "inf");
  EXPECT_EQ(formatNumber(-std::numeric_limits<double>::infinity()), "-inf");
}

class LegParametersTest : public ::testing::Test {};

TEST_F(LegParametersTest, DefaultsAreValid) {
  LegParameters parameters;
  EXPECT_EQ(parameters.validate(), "");
  EXPECT_DOUBLE_EQ(parameters.halfTread(), 0.18);
  EXPECT_DOUBLE_EQ(parameters.controlPeriod(), 0.01);
  EXPECT_EQ(parameters.fifo_capacity, 1024u);
  EXPECT_EQ(parameters.transient, TransientMode::kSynchronized);
}

TEST_F(LegParametersTest, RejectsNonPositiveValuesWithNameAndValue) {
  LegParameters p;
  p.tread = -1;
  EXPECT_EQ(p.validate(), "tread must be > 0, got -1");
  p = LegParameters();
  p.wheel_radius = 0;
  EXPECT_EQ(p.validate(), "wheel_radius must be > 0, got 0");
  p = LegParameters();
  p.max_wheel_speed = -0.5;
  EXPECT_EQ(p.validate(), "max_wheel_speed must be > 0, got -0.5");
  p = LegParameters();
  p.acceleration = 0;
  EXPECT_EQ(p.validate(), "acceleration must be > 0, got 0");
  p = LegParameters();
  p.control_rate = -100;
  EXPECT_EQ(p.validate(), "control_rate must be > 0, got -100");
  p = LegParameters();
  p.fifo_capacity = 0;
  EXPECT_EQ(p.validate(), "fifo_capacity must be >= 1, got 0");
  p.fifo_capacity = 1;
  EXPECT_EQ(p.validate(), "");
}

TEST_F(LegParametersTest, RejectsNonFiniteValues) {
  LegParameters p;
  p.tread = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(p.validate(), "tread must be > 0, got nan");
  p = LegParameters();
  p.acceleration = std::numeric_limits<double>::infinity();
  EXPECT_EQ(p.validate(), "acceleration must be finite, got inf");
  p = LegParameters();
  p.control_rate = -std::numeric_limits<double>::infinity();
  EXPECT_EQ(p.validate(), "control_rate must be finite, got -inf");
}

TEST_F(LegParametersTest, NamesTransientModes) {
  EXPECT_EQ(transientModeFromName("synchronized"), TransientMode::kSynchronized);
  EXPECT_EQ(transientModeFromName("independent"), TransientMode::kIndependent);
  EXPECT_FALSE(transientModeFromName("sync").has_value());
  EXPECT_FALSE(transientModeFromName("").has_value());
  EXPECT_STREQ(transientModeName(TransientMode::kSynchronized), "synchronized");
  EXPECT_STREQ(transientModeName(TransientMode::kIndependent), "independent");
}

class ReplyTest : public ::testing::Test {};

TEST_F(ReplyTest, NamesEveryReplyKind) {
  EXPECT_STREQ(replyKindName(Reply::Kind::kAccepted), "ACCEPTED");
  EXPECT_STREQ(replyKindName(Reply::Kind::kStarted), "STARTED");
  EXPECT_STREQ(replyKindName(Reply::Kind::kTerminated), "TERMINATED");
  EXPECT_STREQ(replyKindName(Reply::Kind::kCancelled), "CANCELLED");
  EXPECT_STREQ(replyKindName(Reply::Kind::kAborted), "ABORTED");
  EXPECT_STREQ(replyKindName(Reply::Kind::kValue), "VALUE");
  EXPECT_STREQ(replyKindName(Reply::Kind::kSignal), "SIGNAL");
  EXPECT_STREQ(replyKindName(Reply::Kind::kError), "ERROR");
}

}  // namespace
}  // namespace core
}  // namespace yamabico_leg
