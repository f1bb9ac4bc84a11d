#include "losses/loss_weights.h"

#include <cmath>
#include <limits>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace ssli::losses {
namespace {

TEST(LossWeightsTest, TotalAddsEnabledPretextTermsTimesLambda) {
  LossWeights w;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(TotalLoss(w, 1.5, 0.25, {nan, nan, nan, nan}), 1.75);  // baseline: main only
  w.enabled = {true, false, true, false};
  w.lambda = {1.0, 9.0, 0.5, 9.0};
  EXPECT_EQ(TotalLoss(w, 1.5, 0.25, {2.0, nan, 4.0, nan}), 1.75 + 2.0 + 2.0);
}

TEST(LossWeightsTest, DefaultsAreLambdaOneAndInvalidLambdaIsNamed) {
  LossWeights w;
  std::string error;
  EXPECT_TRUE(w.IsValid(&error));
  for (double l : w.lambda) EXPECT_EQ(l, 1.0);
  w.lambda[2] = -1;
  EXPECT_FALSE(w.IsValid(&error));
  EXPECT_THAT(error, ::testing::HasSubstr("LossWeights.lambda[2] (direction_of_movement)"));
}

TEST(LossWeightsTest, TermNamesFollowThePretextTaskOrder) {
  const auto& names = CostTermNames();
  EXPECT_STREQ(names[0], "trajectory_regression");
  EXPECT_STREQ(names[1], "mode_confidence");
  EXPECT_STREQ(names[2], "range_gap");
  EXPECT_STREQ(names[3], "closest_distance");
  EXPECT_STREQ(names[4], "direction_of_movement");
  EXPECT_STREQ(names[5], "interaction_type");
}

}  // namespace
}  // namespace ssli::losses
