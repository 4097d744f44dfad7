// Unit tests of CoordinateBase: SS as whole metres plus an offset, DD as whole turns plus an
// offset. Expected values by hand or from 60-digit decimal arithmetic (python's decimal with pi to
// 60 digits), never from the class itself.
#include "yamabico_leg/core/engine/coordinate_base.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace yamabico_leg {
namespace core {
namespace engine {
namespace {

TEST(CoordinateBaseTest, FreshBaseIsZero) {
  const CoordinateBase base;
  EXPECT_EQ(base.ss(0.25), 0.25);
  EXPECT_EQ(base.dd(-1.5), -1.5);
  EXPECT_EQ(base.ssOffset(3.0), 3.0);
  EXPECT_EQ(base.ddOffset(3.0), 3.0);
}

// 16000000.123 as a double is 16000000 + 0.12299999967217445 (its fraction, exactly).
TEST(CoordinateBaseTest, SsUpdateTakesTheWholeMetres) {
  CoordinateBase base;
  const double offset = base.setSs(16000000.123);
  EXPECT_EQ(base.ssBase(), 16000000.0);
  EXPECT_EQ(offset, 0.12299999967217445);
  EXPECT_EQ(base.ss(offset), 16000000.123);
  // A target 1.5 m ahead: its offset keeps the small number's spacing.
  EXPECT_EQ(base.ssOffset(16000001.5), 1.5);
  EXPECT_EQ(base.setSs(-2.75), 0.25);  // nearest whole metre: -3
  EXPECT_EQ(base.ssBase(), -3.0);
}

// 1e7 rad = 1591549 turns + 2.707543636322236036... rad (60-digit decimal).
TEST(CoordinateBaseTest, DdUpdateTakesTheWholeTurns) {
  CoordinateBase base;
  const double offset = base.setDd(1e7);
  EXPECT_EQ(base.turns(), 1591549.0);
  EXPECT_NEAR(offset, 2.707543636322236, 1e-15);
  EXPECT_DOUBLE_EQ(base.dd(offset), 1e7);
  // cos and sin of the offset are those of DD: the heading the path integration turns with.
  EXPECT_NEAR(std::cos(offset), std::cos(2.707543636322236), 1e-15);
  // A target half a radian further: its offset.
  EXPECT_NEAR(base.ddOffset(10000000.5), 3.207543636322236, 1e-15);
}

TEST(CoordinateBaseTest, RebaseMovesWholeMetresPastTheThreshold) {
  CoordinateBase base;
  EXPECT_EQ(base.rebaseSs(63.9), 0.0);
  EXPECT_EQ(base.rebaseSs(-63.9), 0.0);
  EXPECT_EQ(base.ssBase(), 0.0);
  EXPECT_EQ(base.rebaseSs(64.7), -65.0);
  EXPECT_EQ(base.ssBase(), 65.0);
  EXPECT_NEAR(base.ss(64.7 - 65.0), 64.7, 1e-14);
  EXPECT_EQ(base.rebaseSs(-100.2), 100.0);
  EXPECT_EQ(base.ssBase(), -35.0);
}

// 100 rad: 16 turns = 100.53096491487338 rad (60-digit decimal, rounded to a double).
TEST(CoordinateBaseTest, RebaseMovesWholeTurnsPastTheThreshold) {
  CoordinateBase base;
  EXPECT_EQ(base.rebaseDd(63.0), 0.0);
  EXPECT_DOUBLE_EQ(base.rebaseDd(100.0), -100.53096491487338);
  EXPECT_EQ(base.turns(), 16.0);
  EXPECT_NEAR(base.dd(100.0 - 100.53096491487338), 100.0, 1e-14);
  EXPECT_NEAR(base.ddOffset(100.0), 100.0 - 100.53096491487338, 1e-14);
}

TEST(CoordinateBaseTest, NotAFiniteOffsetMovesNothing) {
  CoordinateBase base;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(base.rebaseSs(nan), 0.0);
  EXPECT_EQ(base.rebaseDd(nan), 0.0);
  EXPECT_EQ(base.rebaseSs(inf), 0.0);
  EXPECT_EQ(base.rebaseDd(-inf), 0.0);
  EXPECT_EQ(base.ssBase(), 0.0);
  EXPECT_EQ(base.turns(), 0.0);
}

}  // namespace
}  // namespace engine
}  // namespace core
}  // namespace yamabico_leg
