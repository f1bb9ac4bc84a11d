#include "losses/best_mode.h"

#include <vector>

#include <gtest/gtest.h>

namespace ssli::losses {
namespace {

// K = 3 modes, T = 3 steps, one actor valid at steps 0 and 1 only: its
// endpoint is step 1, never step 2.
TEST(BestModeTest, ArgminOfEndpointErrorAtTheLastValidStep) {
  const std::vector<float> future = {0, 0, 0, 0, 7, 7};
  const std::vector<float> valid = {1, 1, 0};
  FutureTruth truth(1, 3, future.data(), valid.data());
  // Step 1 endpoints: mode 0 (3, 4) -> 5 m, mode 1 (1, 0) -> 1 m, mode 2
  // (0, 2) -> 2 m. Mode 0 is exact at the invalid step 2, which must not count.
  const std::vector<double> reg = {0, 0, 3, 4, 7, 7,   // mode 0: steps 0, 1, 2
                                   0, 0, 1, 0, 9, 9,   // mode 1
                                   0, 0, 0, 2, 9, 9};  // mode 2
  const std::vector<BestMode> best = FindBestModes(truth, 3, reg.data());
  ASSERT_EQ(best.size(), 1u);
  EXPECT_EQ(best[0].mode, 1);
  EXPECT_EQ(best[0].last_step, 1);
  EXPECT_DOUBLE_EQ(best[0].endpoint_error, 1.0);
}

TEST(BestModeTest, TieGoesToTheLowestModeAndNoFutureGivesMinusOne) {
  const std::vector<float> future = {0, 0, 0, 0};
  const std::vector<float> valid = {1, 0};  // actor 0 at step 0; actor 1 never
  FutureTruth truth(2, 1, future.data(), valid.data());
  const std::vector<double> reg = {3, 4, 0, 5, 4, 3,   // actor 0: three modes at 5 m
                                   0, 0, 0, 0, 0, 0};  // actor 1: irrelevant
  const std::vector<BestMode> best = FindBestModes(truth, 3, reg.data());
  EXPECT_EQ(best[0].mode, 0);
  EXPECT_DOUBLE_EQ(best[0].endpoint_error, 5.0);
  EXPECT_EQ(best[1].mode, -1);
  EXPECT_EQ(truth.num_actors_with_future(), 1);
  EXPECT_EQ(truth.num_valid_steps(), 1);
}

}  // namespace
}  // namespace ssli::losses
