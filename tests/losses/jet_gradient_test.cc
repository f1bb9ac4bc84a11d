// Each cost functor's gradient through ceres::Jet against central finite
// differences in double, on inputs of the real shapes (K = 6, T = 30).
#include "losses/jet_gradient.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "losses/closest_distance_cost.h"
#include "losses/direction_of_movement_cost.h"
#include "losses/interaction_type_cost.h"
#include "losses/mode_confidence_cost.h"
#include "losses/range_gap_cost.h"
#include "losses/trajectory_regression_cost.h"
#include "tests/losses/finite_differences.h"

namespace ssli::losses {
namespace {

using test::CentralDifferences;
using test::UniformValues;

constexpr int kModes = 6;
constexpr int kSteps = 30;
constexpr double kStep = 1e-6;

// Largest |a - b| / max(1, |a|, |b|).
template <size_t N>
double MaxError(const std::array<std::vector<double>, N>& a,
                const std::array<std::vector<double>, N>& b) {
  double worst = 0;
  for (size_t i = 0; i < N; ++i) {
    EXPECT_EQ(a[i].size(), b[i].size());
    for (size_t j = 0; j < a[i].size(); ++j) {
      const double scale = std::max({1.0, std::abs(a[i][j]), std::abs(b[i][j])});
      worst = std::max(worst, std::abs(a[i][j] - b[i][j]) / scale);
    }
  }
  return worst;
}

template <size_t N>
double MaxAbs(const std::array<std::vector<double>, N>& a) {
  double m = 0;
  for (const auto& v : a) {
    for (double x : v) m = std::max(m, std::abs(x));
  }
  return m;
}

// Four actors: 0 fully observed, 1 with a gap and an early end, 2 without a
// future, 3 valid at the first step only. Predictions are the truth plus
// +-1.5 m noise per mode, so both Smooth-L1 branches and the max-margin
// terms occur.
struct MainLossInputs {
  std::vector<float> future, valid;
  std::vector<double> reg, cls;
  MainLossInputs() {
    const int n = 4;
    const std::vector<double> gt = UniformValues(n * kSteps * 2, 11, -20, 20);
    future.assign(gt.begin(), gt.end());
    valid.assign(n * kSteps, 0.0f);
    for (int t = 0; t < kSteps; ++t) valid[0 * kSteps + t] = 1;
    for (int t = 0; t < 20; ++t) valid[1 * kSteps + t] = (t == 5) ? 0 : 1;
    valid[3 * kSteps + 0] = 1;
    const std::vector<double> noise = UniformValues(n * kModes * kSteps * 2, 12, -1.5, 1.5);
    reg.resize(noise.size());
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < kModes; ++k) {
        for (int t = 0; t < kSteps; ++t) {
          for (int c = 0; c < 2; ++c) {
            const int64_t o = RegIndex(i, k, t, kModes, kSteps) + c;
            reg[o] = future[(i * kSteps + t) * 2 + c] + noise[o];
          }
        }
      }
    }
    cls = UniformValues(n * kModes, 13, -0.3, 0.3);
  }
  FutureTruth truth() const { return FutureTruth(4, kSteps, future.data(), valid.data()); }
};

// cost = sum_i x_i * y_i + x_0^3: dx_i = y_i (+ 3 x_0^2), dy_i = x_i.
struct Bilinear {
  template <typename T>
  bool operator()(const T* x, const T* y, T* cost) const {
    *cost = x[0] * x[0] * x[0];
    for (int i = 0; i < 21; ++i) *cost += x[i] * y[i];
    return true;
  }
};

TEST(JetGradientTest, MatchesAnalyticGradientOfABilinearFunctor) {
  const std::vector<double> x = UniformValues(21, 1, -2, 2), y = UniformValues(21, 2, -2, 2);
  double value = 0;
  std::array<std::vector<double>, 2> g;
  ASSERT_TRUE(JetGradient<8>(Bilinear{}, std::array<std::span<const double>, 2>{x, y}, &value,
                             &g));  // 42 directions: 6 passes, the last partial
  double expected = x[0] * x[0] * x[0];
  for (int i = 0; i < 21; ++i) expected += x[i] * y[i];
  EXPECT_NEAR(value, expected, 1e-12);
  for (int i = 0; i < 21; ++i) {
    EXPECT_NEAR(g[0][i], y[i] + (i == 0 ? 3 * x[0] * x[0] : 0.0), 1e-12) << i;
    EXPECT_NEAR(g[1][i], x[i], 1e-12) << i;
  }
}

TEST(JetGradientTest, TrajectoryRegressionMatchesFiniteDifferences) {
  MainLossInputs in;
  TrajectoryRegressionCost cost(in.truth(), kModes);
  const std::array<std::span<const double>, 1> x = {in.reg};
  double value = 0;
  std::array<std::vector<double>, 1> jet, fd;
  ASSERT_TRUE(JetGradient(cost, x, &value, &jet));
  ASSERT_TRUE(CentralDifferences(cost, x, kStep, &fd));
  EXPECT_GT(value, 0.1);
  EXPECT_GT(MaxAbs(jet), 1e-3);
  EXPECT_LT(MaxError(jet, fd), 1e-7);
  // Only k*'s valid steps carry a derivative: actors 0, 1 and 3 contribute
  // 30 + 19 + 1 steps of 2 coordinates (the gap and the early end excluded).
  int nonzero = 0;
  for (double d : jet[0]) nonzero += d != 0.0;
  EXPECT_LE(nonzero, 2 * (30 + 19 + 1));
  EXPECT_GE(nonzero, 2 * (30 + 19 + 1) - 5);  // an exact zero difference is possible, rare
}

TEST(JetGradientTest, ModeConfidenceMatchesFiniteDifferences) {
  MainLossInputs in;
  ModeConfidenceCost cost(in.truth(), kModes);
  const std::array<std::span<const double>, 2> x = {in.reg, in.cls};
  double value = 0;
  std::array<std::vector<double>, 2> jet, fd;
  ASSERT_TRUE(JetGradient(cost, x, &value, &jet));
  ASSERT_TRUE(CentralDifferences(cost, x, kStep, &fd));
  EXPECT_GT(value, 0.01);
  EXPECT_GT(MaxAbs(jet), 1e-3);
  EXPECT_LT(MaxError(jet, fd), 1e-7);
}

// Pairs of 3 targets over 8 pair rows, with masked and mode-less pairs.
template <typename Label>
std::vector<PretextPairLabel<Label>> Pairs(const std::vector<Label>& labels) {
  const int targets[8] = {0, 0, 0, 4, 4, 9, 9, 9};
  const int modes[8] = {5, 5, 5, 0, 0, 2, 2, 2};
  const bool valid[8] = {true, false, true, true, true, true, true, false};
  std::vector<PretextPairLabel<Label>> pairs;
  for (int p = 0; p < 8; ++p) pairs.push_back({targets[p], modes[p], valid[p], labels[p]});
  return pairs;
}

TEST(JetGradientTest, RangeGapMatchesFiniteDifferences) {
  RangeGapCost cost(Pairs<double>({3, 4, 5, 6, 7, 8, 9, 10}), kModes);
  // Predictions within +-3 m of the labels: both Smooth-L1 branches.
  std::vector<double> rg = UniformValues(8 * kModes, 21, -3, 3);
  for (int p = 0; p < 8; ++p) {
    for (int k = 0; k < kModes; ++k) rg[p * kModes + k] += 3 + p;
  }
  const std::array<std::span<const double>, 1> x = {rg};
  double value = 0;
  std::array<std::vector<double>, 1> jet, fd;
  ASSERT_TRUE(JetGradient(cost, x, &value, &jet));
  ASSERT_TRUE(CentralDifferences(cost, x, kStep, &fd));
  EXPECT_GT(MaxAbs(jet), 1e-3);
  EXPECT_LT(MaxError(jet, fd), 1e-7);
}

template <typename Cost>
void CheckClassCost(uint64_t seed) {
  std::vector<int> labels;
  for (int p = 0; p < 8; ++p) labels.push_back(p % Cost::kNumClasses);
  Cost cost(Pairs<int>(labels), kModes);
  const std::vector<double> logits = UniformValues(8 * kModes * Cost::kNumClasses, seed, -3, 3);
  const std::array<std::span<const double>, 1> x = {logits};
  double value = 0;
  std::array<std::vector<double>, 1> jet, fd;
  ASSERT_TRUE(JetGradient(cost, x, &value, &jet));
  ASSERT_TRUE(CentralDifferences(cost, x, kStep, &fd));
  EXPECT_GT(value, 0.1);
  EXPECT_GT(MaxAbs(jet), 1e-3);
  EXPECT_LT(MaxError(jet, fd), 1e-7);
  // Each scored pair's softmax gradient sums to zero over its classes.
  for (int p = 0; p < 8; ++p) {
    for (int k = 0; k < kModes; ++k) {
      double s = 0;
      for (int c = 0; c < Cost::kNumClasses; ++c)
        s += jet[0][(p * kModes + k) * Cost::kNumClasses + c];
      EXPECT_NEAR(s, 0.0, 1e-12);
    }
  }
}

TEST(JetGradientTest, ClosestDistanceMatchesFiniteDifferences) {
  CheckClassCost<ClosestDistanceCost>(31);
}
TEST(JetGradientTest, DirectionOfMovementMatchesFiniteDifferences) {
  CheckClassCost<DirectionOfMovementCost>(32);
}
TEST(JetGradientTest, InteractionTypeMatchesFiniteDifferences) {
  CheckClassCost<InteractionTypeCost>(33);
}

}  // namespace
}  // namespace ssli::losses
