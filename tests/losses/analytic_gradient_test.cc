// Each cost's analytic Gradient() against its Jet gradient (and its value
// against operator()), in double, plus the float version against double.
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "losses/closest_distance_cost.h"
#include "losses/direction_of_movement_cost.h"
#include "losses/interaction_type_cost.h"
#include "losses/jet_gradient.h"
#include "losses/mode_confidence_cost.h"
#include "losses/range_gap_cost.h"
#include "losses/trajectory_regression_cost.h"
#include "tests/losses/finite_differences.h"

namespace ssli::losses {
namespace {

using test::UniformValues;

constexpr int kModes = 6;
constexpr int kSteps = 30;

double MaxAbsDifference(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::abs(a[i] - b[i]));
  return worst;
}

// Three actors (one without a future, one with gaps); predictions within
// +-1.5 m of the truth.
struct MainInputs {
  std::vector<float> future, valid;
  std::vector<double> reg, cls;
  MainInputs() {
    const std::vector<double> gt = UniformValues(3 * kSteps * 2, 41, -30, 30);
    future.assign(gt.begin(), gt.end());
    valid.assign(3 * kSteps, 1.0f);
    for (int t = 0; t < kSteps; ++t) valid[1 * kSteps + t] = 0;
    for (int t = 10; t < kSteps; t += 3) valid[2 * kSteps + t] = 0;
    const std::vector<double> noise = UniformValues(3 * kModes * kSteps * 2, 42, -1.5, 1.5);
    reg.resize(noise.size());
    for (int i = 0; i < 3; ++i) {
      for (int k = 0; k < kModes; ++k) {
        for (int t = 0; t < kSteps; ++t) {
          for (int c = 0; c < 2; ++c) {
            const int64_t o = RegIndex(i, k, t, kModes, kSteps) + c;
            reg[o] = future[(i * kSteps + t) * 2 + c] + noise[o];
          }
        }
      }
    }
    cls = UniformValues(3 * kModes, 43, -0.4, 0.4);
  }
  FutureTruth truth() const { return FutureTruth(3, kSteps, future.data(), valid.data()); }
};

TEST(AnalyticGradientTest, TrajectoryRegression) {
  MainInputs in;
  TrajectoryRegressionCost cost(in.truth(), kModes);
  double value = 0, jet_value = 0, plain = 0;
  std::vector<double> grad(in.reg.size());
  ASSERT_TRUE(cost.Gradient(in.reg.data(), &value, grad.data()));
  ASSERT_TRUE(cost(in.reg.data(), &plain));
  std::array<std::vector<double>, 1> jet;
  ASSERT_TRUE(JetGradient(cost, std::array<std::span<const double>, 1>{in.reg}, &jet_value, &jet));
  EXPECT_EQ(value, plain);
  EXPECT_LT(MaxAbsDifference(grad, jet[0]), 1e-15);
  EXPECT_GT(*std::max_element(grad.begin(), grad.end()), 1e-3);

  std::vector<float> regf(in.reg.begin(), in.reg.end()), gradf(regf.size());
  float valuef = 0;
  ASSERT_TRUE(cost.Gradient(regf.data(), &valuef, gradf.data()));
  EXPECT_NEAR(valuef, value, 1e-5 * value);
  for (size_t i = 0; i < grad.size(); ++i) ASSERT_NEAR(gradf[i], grad[i], 1e-6) << i;
}

TEST(AnalyticGradientTest, ModeConfidence) {
  MainInputs in;
  ModeConfidenceCost cost(in.truth(), kModes);
  double value = 0, jet_value = 0;
  std::vector<double> grad(in.cls.size());
  ASSERT_TRUE(cost.Gradient(in.reg.data(), in.cls.data(), &value, grad.data()));
  std::array<std::vector<double>, 2> jet;
  ASSERT_TRUE(
      JetGradient(cost, std::array<std::span<const double>, 2>{in.reg, in.cls}, &jet_value, &jet));
  EXPECT_EQ(value, jet_value);
  EXPECT_GT(value, 0.0);
  EXPECT_LT(MaxAbsDifference(grad, jet[1]), 1e-15);
}

template <typename Label>
std::vector<PretextPairLabel<Label>> Pairs(const std::vector<Label>& labels) {
  const int targets[6] = {0, 0, 3, 3, 3, 8};
  const int modes[6] = {1, 1, 4, 4, 4, -1};
  const bool valid[6] = {true, true, false, true, true, true};
  std::vector<PretextPairLabel<Label>> pairs;
  for (int p = 0; p < 6; ++p) pairs.push_back({targets[p], modes[p], valid[p], labels[p]});
  return pairs;
}

TEST(AnalyticGradientTest, RangeGap) {
  RangeGapCost cost(Pairs<double>({1, 5, 9, 2, 30, 4}), kModes);
  std::vector<double> rg = UniformValues(6 * kModes, 44, -3, 3);
  for (int p = 0; p < 6; ++p) {
    for (int k = 0; k < kModes; ++k)
      rg[p * kModes + k] += std::vector<double>{1, 5, 9, 2, 30, 4}[p];
  }
  double value = 0, jet_value = 0;
  std::vector<double> grad(rg.size());
  ASSERT_TRUE(cost.Gradient(rg.data(), &value, grad.data()));
  std::array<std::vector<double>, 1> jet;
  ASSERT_TRUE(JetGradient(cost, std::array<std::span<const double>, 1>{rg}, &jet_value, &jet));
  EXPECT_EQ(value, jet_value);
  EXPECT_LT(MaxAbsDifference(grad, jet[0]), 1e-15);
}

template <typename Cost>
void CheckClassGradient(uint64_t seed) {
  std::vector<int> labels;
  for (int p = 0; p < 6; ++p) labels.push_back((p * 3) % Cost::kNumClasses);
  Cost cost(Pairs<int>(labels), kModes);
  const std::vector<double> logits = UniformValues(6 * kModes * Cost::kNumClasses, seed, -4, 4);
  double value = 0, jet_value = 0;
  std::vector<double> grad(logits.size());
  ASSERT_TRUE(cost.Gradient(logits.data(), &value, grad.data()));
  std::array<std::vector<double>, 1> jet;
  ASSERT_TRUE(JetGradient(cost, std::array<std::span<const double>, 1>{logits}, &jet_value, &jet));
  EXPECT_NEAR(value, jet_value, 1e-14);
  EXPECT_LT(MaxAbsDifference(grad, jet[0]), 1e-14);
  EXPECT_GT(*std::max_element(grad.begin(), grad.end()), 1e-3);

  std::vector<float> logitsf(logits.begin(), logits.end()), gradf(logits.size());
  float valuef = 0;
  ASSERT_TRUE(cost.Gradient(logitsf.data(), &valuef, gradf.data()));
  EXPECT_NEAR(valuef, value, 1e-5 * value);
  for (size_t i = 0; i < grad.size(); ++i) ASSERT_NEAR(gradf[i], grad[i], 1e-6) << i;
}

TEST(AnalyticGradientTest, ClosestDistance) { CheckClassGradient<ClosestDistanceCost>(45); }
TEST(AnalyticGradientTest, DirectionOfMovement) { CheckClassGradient<DirectionOfMovementCost>(46); }
TEST(AnalyticGradientTest, InteractionType) { CheckClassGradient<InteractionTypeCost>(47); }

}  // namespace
}  // namespace ssli::losses
