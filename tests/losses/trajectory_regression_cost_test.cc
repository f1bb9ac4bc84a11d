#include "losses/trajectory_regression_cost.h"

#include <cmath>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

namespace ssli::losses {
namespace {

// K = 2, T = 2. Actor 0 valid at both steps, actor 1 at step 0 only (its
// step-1 truth is garbage), actor 2 never.
struct Example {
  std::vector<float> future = {0,  0,  1,  0,   // actor 0
                               10, 10, 99, 99,  // actor 1
                               0,  0,  0,  0};  // actor 2
  std::vector<float> valid = {1, 1, 1, 0, 0, 0};
  std::vector<double> reg = {
      0.5,  0,  3,  0,  2,  1,  1, 0.5,  // actor 0: mode 0 ends 2 m off, mode 1 0.5 m
      10.2, 10, 50, 50, 13, 14, 0, 0,    // actor 1: mode 0 0.2 m off at step 0, mode 1 5 m
      5,    5,  5,  5,  5,  5,  5, 5};   // actor 2: no future, not scored
  FutureTruth truth() const { return FutureTruth(3, 2, future.data(), valid.data()); }
};

TEST(TrajectoryRegressionCostTest, HandComputedValue) {
  Example e;
  TrajectoryRegressionCost cost(e.truth(), 2);
  // Actor 0, k* = 1: step 0 d = (2, 1) -> 1.5 + 0.5; step 1 d = (0, 0.5) ->
  // 0 + 0.125. Actor 1, k* = 0: step 0 d = (0.2, 0) -> 0.02 (step 1 invalid).
  // (2.125 + 0.02) / 3 valid (actor, step) pairs.
  double value = 0;
  ASSERT_TRUE(cost(e.reg.data(), &value));
  EXPECT_NEAR(value, 2.145 / 3.0, 1e-12);
  EXPECT_EQ(cost.num_terms(), 3);
}

TEST(TrajectoryRegressionCostTest, FloatAgreesWithDouble) {
  Example e;
  TrajectoryRegressionCost cost(e.truth(), 2);
  std::vector<float> reg(e.reg.begin(), e.reg.end());
  float value = 0;
  ASSERT_TRUE(cost(reg.data(), &value));
  EXPECT_NEAR(value, 2.145 / 3.0, 1e-6);
}

TEST(TrajectoryRegressionCostTest, NoValidStepCostsZero) {
  const std::vector<float> future(4, 0.0f), valid(2, 0.0f);
  TrajectoryRegressionCost cost(FutureTruth(1, 2, future.data(), valid.data()), 1);
  const std::vector<double> reg = {1, 2, 3, 4};
  double value = -1;
  ASSERT_TRUE(cost(reg.data(), &value));
  EXPECT_EQ(value, 0.0);
}

TEST(TrajectoryRegressionCostTest, NonFiniteInputFailsEvenInAnUnselectedMode) {
  Example e;
  TrajectoryRegressionCost cost(e.truth(), 2);
  e.reg[2] = std::numeric_limits<double>::quiet_NaN();  // actor 0, mode 0 (not k*)
  double value = 0;
  EXPECT_FALSE(cost(e.reg.data(), &value));
  e.reg[2] = 3;
  e.reg[18] = std::numeric_limits<double>::infinity();  // actor 2, which has no future
  EXPECT_FALSE(cost(e.reg.data(), &value));
}

}  // namespace
}  // namespace ssli::losses
