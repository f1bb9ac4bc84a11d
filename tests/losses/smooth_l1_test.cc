#include "losses/smooth_l1.h"

#include <gtest/gtest.h>

namespace ssli::losses {
namespace {

TEST(SmoothL1Test, QuadraticInsideBetaLinearOutside) {
  EXPECT_DOUBLE_EQ(SmoothL1(0.5), 0.125);  // 0.5 * 0.25
  EXPECT_DOUBLE_EQ(SmoothL1(-0.5), 0.125);
  EXPECT_DOUBLE_EQ(SmoothL1(2.0), 1.5);  // 2 - 0.5
  EXPECT_DOUBLE_EQ(SmoothL1(-3.0), 2.5);
  EXPECT_DOUBLE_EQ(SmoothL1(1.0), 0.5);  // both branches meet at |d| = beta
  EXPECT_DOUBLE_EQ(SmoothL1(0.0), 0.0);
}

TEST(SmoothL1Test, BetaScalesTheQuadraticZone) {
  EXPECT_DOUBLE_EQ(SmoothL1(1.0, 2.0), 0.25);  // 0.5 * 1 / 2
  EXPECT_DOUBLE_EQ(SmoothL1(3.0, 2.0), 2.0);   // 3 - 1
}

TEST(SmoothL1Test, FloatMatchesDouble) {
  EXPECT_FLOAT_EQ(SmoothL1(0.25f), 0.03125f);
  EXPECT_FLOAT_EQ(SmoothL1(-4.0f), 3.5f);
}

}  // namespace
}  // namespace ssli::losses
