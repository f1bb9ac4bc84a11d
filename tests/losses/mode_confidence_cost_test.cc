#include "losses/mode_confidence_cost.h"

#include <array>
#include <limits>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "losses/jet_gradient.h"

namespace ssli::losses {
namespace {

// K = 3, T = 1, truth (0, 0) for every actor; positions are endpoints.
struct Example {
  std::vector<float> future = {0, 0, 0, 0, 0, 0};
  std::vector<float> valid = {1, 1, 1};
  std::vector<double> reg = {
      1.0, 0, 0.5, 0, 0.6, 0,   // actor 0: errors 1, 0.5 (k*), 0.6 (only 0.1 worse: ignored)
      3.0, 0, 4.0, 0, 5.0, 0,   // actor 1: best error 3 m >= 2 m: no term at all
      1.0, 0, 2.0, 0, 2.0, 0};  // actor 2: errors 1 (k*), 2, 2
  std::vector<double> cls = {
      0.3, 0.4,  5.0,   // actor 0: mode 0 gap 0.4 - 0.3 = 0.1 < 0.2: term 0.1
      9.0, 0.0,  0.0,   // actor 1
      0.2, -0.3, 0.5};  // actor 2: mode 1 gap 0.5 (inactive), mode 2 gap -0.3: term 0.5
  FutureTruth truth() const { return FutureTruth(3, 1, future.data(), valid.data()); }
};

TEST(ModeConfidenceCostTest, HandComputedValueNormalisedByActiveTerms) {
  Example e;
  ModeConfidenceCost cost(e.truth(), 3);
  // Active terms 0.1 and 0.5; LaneGCN divides by their count (2), not by the
  // 3 eligible (actor, mode) pairs.
  double value = 0;
  ASSERT_TRUE(cost(e.reg.data(), e.cls.data(), &value));
  EXPECT_NEAR(value, 0.3, 1e-12);
}

TEST(ModeConfidenceCostTest, JetGradientIsPlusMinusOneOverCountAndZeroForReg) {
  Example e;
  ModeConfidenceCost cost(e.truth(), 3);
  double value = 0;
  std::array<std::vector<double>, 2> g;
  ASSERT_TRUE(
      JetGradient<8>(cost, std::array<std::span<const double>, 2>{e.reg, e.cls}, &value, &g));
  EXPECT_NEAR(value, 0.3, 1e-12);
  // Actor 0: k* = 1 (-1/2), mode 0 (+1/2); actor 2: k* = 0 (-1/2), mode 2 (+1/2).
  const std::vector<double> expected_cls = {0.5, -0.5, 0, 0, 0, 0, -0.5, 0, 0.5};
  for (int j = 0; j < 9; ++j) EXPECT_DOUBLE_EQ(g[1][j], expected_cls[j]) << j;
  for (double d : g[0]) EXPECT_EQ(d, 0.0);
}

TEST(ModeConfidenceCostTest, NoActiveTermCostsZero) {
  Example e;
  // Each k* leads every eligible mode by exactly the margin.
  e.cls = {0.0, 0.2, 0.0, 0.0, 0.0, 0.0, 0.2, 0.0, 0.0};
  ModeConfidenceCost cost(e.truth(), 3);
  double value = -1;
  ASSERT_TRUE(cost(e.reg.data(), e.cls.data(), &value));
  EXPECT_EQ(value, 0.0);  // gaps of exactly 0.2 are not < 0.2
}

TEST(ModeConfidenceCostTest, FloatAgreesWithDouble) {
  Example e;
  ModeConfidenceCost cost(e.truth(), 3);
  std::vector<float> reg(e.reg.begin(), e.reg.end()), cls(e.cls.begin(), e.cls.end());
  float value = 0;
  ASSERT_TRUE(cost(reg.data(), cls.data(), &value));
  EXPECT_NEAR(value, 0.3, 1e-6);
}

TEST(ModeConfidenceCostTest, NonFiniteScoreFails) {
  Example e;
  e.cls[3] = std::numeric_limits<double>::quiet_NaN();  // actor 1, which has no term
  ModeConfidenceCost cost(e.truth(), 3);
  double value = 0;
  EXPECT_FALSE(cost(e.reg.data(), e.cls.data(), &value));
}

}  // namespace
}  // namespace ssli::losses
