// The training losses on the tape (losses/tape_losses.h) against the cost
// functors they implement: the same value, and the tape's reverse-mode
// gradient with respect to the network outputs equal to the functor's
// forward-mode ceres::Jet gradient (losses/jet_gradient.h), in double, on
// inputs of the real shapes (K = 6 modes, T = 30 steps) where every branch
// of each cost occurs (both Smooth-L1 zones, active and inactive hinges,
// masked labels, actors and targets without a future).
#include "losses/tape_losses.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <span>
#include <vector>

#include <gtest/gtest.h>

#include "losses/best_mode.h"
#include "losses/closest_distance_cost.h"
#include "losses/direction_of_movement_cost.h"
#include "losses/interaction_type_cost.h"
#include "losses/jet_gradient.h"
#include "losses/mode_confidence_cost.h"
#include "losses/range_gap_cost.h"
#include "losses/trajectory_regression_cost.h"
#include "nets/tape.h"

namespace ssli::losses {
namespace {

using nets::Tape;
using nets::Var;

constexpr int kModes = 6;
constexpr int kSteps = 30;

std::vector<double> Uniform(size_t n, uint32_t seed, double lo, double hi) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(lo, hi);
  std::vector<double> v(n);
  for (double& x : v) x = u(rng);
  return v;
}

// Five actors: 0 and 4 fully observed, 1 with a gap and an early end, 2
// without a future, 3 valid at the first step only. Mode 0 of actors 0, 1
// and 3 lies within centimetres of the truth (best error < 2 m, so their
// hinge terms exist); the other modes are off by up to 4 m, so both
// Smooth-L1 zones occur. Scores are spread over +-0.3, so some hinges are
// active (gap < 0.2) and some are not.
struct MainInputs {
  std::vector<float> future, valid;
  std::vector<double> reg, cls;

  MainInputs() {
    const int n = 5;
    const std::vector<double> gt = Uniform(n * kSteps * 2, 1, -30, 30);
    future.assign(gt.begin(), gt.end());
    valid.assign(n * kSteps, 0.0f);
    for (int t = 0; t < kSteps; ++t) valid[0 * kSteps + t] = valid[4 * kSteps + t] = 1;
    for (int t = 0; t < 22; ++t) valid[1 * kSteps + t] = t == 7 ? 0 : 1;
    valid[3 * kSteps + 0] = 1;
    const std::vector<double> close = Uniform(n * kModes * kSteps * 2, 2, -0.05, 0.05);
    const std::vector<double> far = Uniform(n * kModes * kSteps * 2, 3, -4.0, 4.0);
    reg.resize(close.size());
    for (int i = 0; i < n; ++i) {
      for (int k = 0; k < kModes; ++k) {
        for (int t = 0; t < kSteps; ++t) {
          for (int c = 0; c < 2; ++c) {
            const int64_t o = RegIndex(i, k, t, kModes, kSteps) + c;
            const bool near = k == 0 && i != 4;
            reg[o] = future[(i * kSteps + t) * 2 + c] + (near ? close[o] : far[o]);
          }
        }
      }
    }
    cls = Uniform(n * kModes, 4, -0.3, 0.3);
  }
  int num_actors() const { return 5; }
  FutureTruth Truth() const {
    return FutureTruth(num_actors(), kSteps, future.data(), valid.data());
  }
};

// Largest |a - b| / max(1, |a|, |b|).
double MaxError(const std::vector<double>& a, const std::vector<double>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0;
  for (size_t i = 0; i < a.size() && i < b.size(); ++i) {
    const double scale = std::max({1.0, std::abs(a[i]), std::abs(b[i])});
    worst = std::max(worst, std::abs(a[i] - b[i]) / scale);
  }
  return worst;
}

double MaxAbs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// A parameter leaf on `tape` over `values`, its gradient accumulated in `gradient`.
Var<double> Leaf(Tape<double>* tape, std::vector<double>* values, std::vector<double>* gradient,
                 int rows, int cols) {
  gradient->assign(values->size(), 0.0);
  return tape->Parameter(values->data(), gradient->data(), rows, cols);
}

TEST(TapeLossesTest, TrajectoryRegressionMatchesJetGradientOfItsFunctor) {
  MainInputs in;
  const TrajectoryRegressionCost cost(in.Truth(), kModes);
  double jet_value;
  std::array<std::vector<double>, 1> jet;
  ASSERT_TRUE(JetGradient(cost, std::array<std::span<const double>, 1>{in.reg}, &jet_value, &jet));

  Tape<double> tape;
  std::vector<double> reg = in.reg, gradient;
  const Var<double> loss = TrajectoryRegressionLoss(
      Leaf(&tape, &reg, &gradient, in.num_actors(), kModes * kSteps * 2), in.Truth(), kModes);
  tape.Backward(loss);
  EXPECT_NEAR(loss.value()[0], jet_value, 1e-12 * std::max(1.0, jet_value));
  EXPECT_GT(MaxAbs(jet[0]), 0.0);
  EXPECT_LT(MaxError(gradient, jet[0]), 1e-12);
}

TEST(TapeLossesTest, ModeConfidenceMatchesJetGradientOfItsFunctor) {
  MainInputs in;
  const ModeConfidenceCost cost(in.Truth(), kModes);
  double jet_value;
  std::array<std::vector<double>, 2> jet;
  ASSERT_TRUE(
      JetGradient(cost, std::array<std::span<const double>, 2>{in.reg, in.cls}, &jet_value, &jet));
  ASSERT_GT(jet_value, 0.0) << "the inputs must have active hinge terms";

  Tape<double> tape;
  std::vector<double> reg = in.reg, cls = in.cls, d_reg, d_cls;
  const Var<double> loss =
      ModeConfidenceLoss(Leaf(&tape, &reg, &d_reg, in.num_actors(), kModes * kSteps * 2),
                         Leaf(&tape, &cls, &d_cls, in.num_actors(), kModes), in.Truth(), kModes);
  tape.Backward(loss);
  EXPECT_NEAR(loss.value()[0], jet_value, 1e-12);
  EXPECT_LT(MaxError(d_cls, jet[1]), 1e-12);
  EXPECT_EQ(MaxAbs(d_reg), 0.0);  // the predictions only select k* and the eligible modes
  EXPECT_EQ(MaxAbs(jet[0]), 0.0);
  // Some modes are eligible but not active (gap >= margin): their score gets no gradient.
  int active = 0;
  for (double g : jet[1]) active += g != 0.0;
  EXPECT_GT(active, 0);
  EXPECT_LT(active, static_cast<int>(jet[1].size()));
}

// Pairs of the batch: targets 0 and 2 (rows), target 4 has no best mode
// (no future: not scored), pair 3 is masked.
template <typename Label>
std::vector<PretextPairLabel<Label>> Pairs(const std::vector<Label>& labels) {
  return {{0, 3, true, labels[0]},  {0, 1, true, labels[1]},  {2, 5, true, labels[2]},
          {2, 0, false, labels[3]}, {4, -1, true, labels[4]}, {2, 2, true, labels[5]}};
}

TEST(TapeLossesTest, RangeGapMatchesJetGradientOfItsFunctor) {
  // Labels 0.5-20 m and predictions within +-3 m of them: both Smooth-L1 zones.
  const std::vector<double> labels = {12.0, 3.5, 0.5, 7.0, 20.0, 9.25};
  const std::vector<RangeGapPair> pairs = Pairs(labels);
  std::vector<double> rg(pairs.size() * kModes);
  const std::vector<double> noise = Uniform(rg.size(), 5, -3, 3);
  for (size_t p = 0; p < pairs.size(); ++p) {
    for (int k = 0; k < kModes; ++k) rg[p * kModes + k] = labels[p] + noise[p * kModes + k];
  }
  const RangeGapCost cost(pairs, kModes);
  double jet_value;
  std::array<std::vector<double>, 1> jet;
  ASSERT_TRUE(JetGradient(cost, std::array<std::span<const double>, 1>{rg}, &jet_value, &jet));

  Tape<double> tape;
  std::vector<double> values = rg, gradient;
  const Var<double> loss = RangeGapLoss(
      Leaf(&tape, &values, &gradient, static_cast<int>(pairs.size()), kModes), pairs, kModes);
  tape.Backward(loss);
  EXPECT_NEAR(loss.value()[0], jet_value, 1e-12 * std::max(1.0, jet_value));
  EXPECT_LT(MaxError(gradient, jet[0]), 1e-12);
  // Exactly the four scored pairs' k* entries carry a gradient.
  int nonzero = 0;
  for (double g : jet[0]) nonzero += g != 0.0;
  EXPECT_EQ(nonzero, 4);
}

template <typename Cost>
void ExpectClassLossMatchesFunctor(uint32_t seed) {
  constexpr int kClasses = Cost::kNumClasses;
  std::vector<int> labels(6);
  for (int p = 0; p < 6; ++p) labels[p] = (p * 3 + 1) % kClasses;
  const std::vector<ClassPair> pairs = Pairs(labels);
  const std::vector<double> logits = Uniform(pairs.size() * kModes * kClasses, seed, -4, 4);
  const Cost cost(pairs, kModes);
  double jet_value;
  std::array<std::vector<double>, 1> jet;
  ASSERT_TRUE(JetGradient(cost, std::array<std::span<const double>, 1>{logits}, &jet_value, &jet));

  Tape<double> tape;
  std::vector<double> values = logits, gradient;
  const Var<double> loss = PretextClassLoss(
      Leaf(&tape, &values, &gradient, static_cast<int>(pairs.size()), kModes * kClasses), pairs,
      kModes, kClasses);
  tape.Backward(loss);
  EXPECT_NEAR(loss.value()[0], jet_value, 1e-12 * std::max(1.0, jet_value)) << Cost::kName;
  EXPECT_GT(MaxAbs(jet[0]), 0.0);
  EXPECT_LT(MaxError(gradient, jet[0]), 1e-12) << Cost::kName;
}

TEST(TapeLossesTest, ClassCostsMatchJetGradientsOfTheirFunctors) {
  ExpectClassLossMatchesFunctor<ClosestDistanceCost>(6);
  ExpectClassLossMatchesFunctor<DirectionOfMovementCost>(7);
  ExpectClassLossMatchesFunctor<InteractionTypeCost>(8);
}

TEST(TapeLossesTest, FloatTapeAgreesWithTheDoubleFunctor) {
  MainInputs in;
  Tape<float> tape;
  const std::vector<float> reg(in.reg.begin(), in.reg.end()), cls(in.cls.begin(), in.cls.end());
  const Var<float> r = tape.Constant(in.num_actors(), kModes * kSteps * 2, reg.data());
  const Var<float> c = tape.Constant(in.num_actors(), kModes, cls.data());
  double expected;
  ASSERT_TRUE(TrajectoryRegressionCost(in.Truth(), kModes)(in.reg.data(), &expected));
  EXPECT_NEAR(TrajectoryRegressionLoss(r, in.Truth(), kModes).value()[0], expected,
              1e-5 * expected);
  ASSERT_TRUE(ModeConfidenceCost(in.Truth(), kModes)(in.reg.data(), in.cls.data(), &expected));
  EXPECT_NEAR(ModeConfidenceLoss(r, c, in.Truth(), kModes).value()[0], expected, 1e-6);
}

TEST(TapeLossesTest, TermsWithoutContributionsAreConstantZeros) {
  // No valid future anywhere: no regression or hinge term; no scored pair.
  const std::vector<float> future(2 * kSteps * 2, 1.0f), valid(2 * kSteps, 0.0f);
  const FutureTruth truth(2, kSteps, future.data(), valid.data());
  Tape<double> tape;
  std::vector<double> reg(2 * kModes * kSteps * 2, 0.5), cls(2 * kModes, 0.0), rg(kModes, 1.0);
  std::vector<double> d_reg, d_cls, d_rg;
  const Var<double> vr = Leaf(&tape, &reg, &d_reg, 2, kModes * kSteps * 2);
  const Var<double> vc = Leaf(&tape, &cls, &d_cls, 2, kModes);
  const Var<double> vg = Leaf(&tape, &rg, &d_rg, 1, kModes);
  for (const Var<double>& loss :
       {TrajectoryRegressionLoss(vr, truth, kModes), ModeConfidenceLoss(vr, vc, truth, kModes),
        RangeGapLoss(vg, std::vector<RangeGapPair>{{0, 2, false, 3.0}}, kModes)}) {
    EXPECT_EQ(loss.rows(), 1);
    EXPECT_EQ(loss.cols(), 1);
    EXPECT_EQ(loss.value()[0], 0.0);
    EXPECT_FALSE(loss.requires_grad());
  }
}

}  // namespace
}  // namespace ssli::losses
