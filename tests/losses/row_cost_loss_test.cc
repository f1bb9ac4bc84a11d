// The row-cost tape node (losses/row_cost_loss.h) on every loss term
// against the term's functor: the same value, and the node's reverse-mode
// gradient with respect to the network outputs equal to the whole-batch
// functor's forward-mode ceres::Jet gradient (losses/jet_gradient.h) and to
// its central differences, in double, on inputs of the real shapes (K = 6
// modes, T = 30 steps) where every branch of each cost occurs (both
// Smooth-L1 zones, active and inactive hinges, masked labels, actors and
// targets without a future); a float tape against the double functor.
#include "losses/row_cost_loss.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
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
#include "tests/losses/finite_differences.h"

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

// The node's loss and gradient with respect to `values` (rows x cols),
// swept from the loss with upstream adjoint `seed`.
template <typename Cost>
double NodeGradient(const Cost& cost, const typename Cost::Selection& selection,
                    std::vector<double> values, int rows, int cols, std::vector<double>* gradient,
                    double seed = 1.0) {
  Tape<double> tape;
  const Var<double> loss = RowCostLoss(cost, selection, Leaf(&tape, &values, gradient, rows, cols));
  EXPECT_TRUE(loss.requires_grad());
  tape.Backward(loss, nets::BlockMask::All(), seed);
  return loss.value()[0];
}

std::vector<BestMode> Best(const MainInputs& in) {
  return FindBestModes(in.Truth(), kModes, in.reg.data());
}

TEST(RowCostLossTest, TrajectoryRegressionMatchesJetGradientAndDifferencesOfItsFunctor) {
  MainInputs in;
  const TrajectoryRegressionCost cost(in.Truth(), kModes);
  double jet_value;
  std::array<std::vector<double>, 1> jet, fd;
  ASSERT_TRUE(JetGradient(cost, std::array<std::span<const double>, 1>{in.reg}, &jet_value, &jet));
  ASSERT_TRUE(
      test::CentralDifferences(cost, std::array<std::span<const double>, 1>{in.reg}, 1e-6, &fd));

  std::vector<double> gradient;
  const TrajectoryRegressionCost::Selection selection = cost.Select(Best(in));
  const double value =
      NodeGradient(cost, selection, in.reg, in.num_actors(), kModes * kSteps * 2, &gradient);
  EXPECT_NEAR(value, jet_value, 1e-12 * std::max(1.0, jet_value));
  EXPECT_GT(MaxAbs(jet[0]), 0.0);
  EXPECT_LT(MaxError(gradient, jet[0]), 1e-12);
  EXPECT_LT(MaxError(gradient, fd[0]), 1e-6);
  // One row per valid (actor, step): 30 + 21 + 30 + 1 valid steps, the normaliser.
  EXPECT_EQ(selection.rows.size(), 82u);
  EXPECT_EQ(selection.count, 82);
}

TEST(RowCostLossTest, ModeConfidenceMatchesJetGradientOfItsFunctor) {
  MainInputs in;
  const ModeConfidenceCost cost(in.Truth(), kModes);
  double jet_value;
  std::array<std::vector<double>, 2> jet;
  ASSERT_TRUE(
      JetGradient(cost, std::array<std::span<const double>, 2>{in.reg, in.cls}, &jet_value, &jet));
  ASSERT_GT(jet_value, 0.0) << "the inputs must have active hinge terms";

  std::vector<double> d_cls;
  const ModeConfidenceCost::Selection selection =
      cost.Select(Best(in), in.reg.data(), in.cls.data());
  const double value = NodeGradient(cost, selection, in.cls, in.num_actors(), kModes, &d_cls);
  EXPECT_NEAR(value, jet_value, 1e-12);
  EXPECT_LT(MaxError(d_cls, jet[1]), 1e-12);
  EXPECT_EQ(MaxAbs(jet[0]), 0.0);  // the predictions only select k* and the eligible modes
  // Some modes are eligible but not active (gap >= margin): their score gets no gradient.
  int active = 0;
  for (double g : jet[1]) active += g != 0.0;
  EXPECT_GT(active, 0);
  EXPECT_LT(active, static_cast<int>(jet[1].size()));
  // Each row is one active term (the normaliser): +1/count on its worse
  // mode's score, -1/count on k*'s, which several rows share (the node adds
  // their adjoints).
  ASSERT_GT(selection.count, 1);
  EXPECT_EQ(selection.count, static_cast<int64_t>(selection.rows.size()));
  double sum = 0;
  for (const ModeConfidenceCost::Row& row : selection.rows) {
    EXPECT_DOUBLE_EQ(d_cls[row.input[1]], 1.0 / static_cast<double>(selection.count));
  }
  for (double g : d_cls) sum += g;
  EXPECT_NEAR(sum, 0.0, 1e-15);
}

TEST(RowCostLossTest, UpstreamAdjointScalesTheGradient) {
  MainInputs in;
  const TrajectoryRegressionCost cost(in.Truth(), kModes);
  const TrajectoryRegressionCost::Selection selection = cost.Select(Best(in));
  std::vector<double> once, scaled;
  NodeGradient(cost, selection, in.reg, in.num_actors(), kModes * kSteps * 2, &once);
  NodeGradient(cost, selection, in.reg, in.num_actors(), kModes * kSteps * 2, &scaled, -2.5);
  for (size_t i = 0; i < once.size(); ++i) ASSERT_NEAR(scaled[i], -2.5 * once[i], 1e-15) << i;
}

// Pairs of the batch: targets 0 and 2 (rows), target 4 has no best mode
// (no future: not scored), pair 3 is masked.
template <typename Label>
std::vector<PretextPairLabel<Label>> Pairs(const std::vector<Label>& labels) {
  return {{0, 3, true, labels[0]},  {0, 1, true, labels[1]},  {2, 5, true, labels[2]},
          {2, 0, false, labels[3]}, {4, -1, true, labels[4]}, {2, 2, true, labels[5]}};
}

TEST(RowCostLossTest, RangeGapMatchesJetGradientOfItsFunctor) {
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

  std::vector<double> gradient;
  const double value =
      NodeGradient(cost, cost.selection(), rg, static_cast<int>(pairs.size()), kModes, &gradient);
  EXPECT_NEAR(value, jet_value, 1e-12 * std::max(1.0, jet_value));
  EXPECT_LT(MaxError(gradient, jet[0]), 1e-12);
  // Exactly the four scored pairs' k* entries carry a gradient; two targets.
  int nonzero = 0;
  for (double g : jet[0]) nonzero += g != 0.0;
  EXPECT_EQ(nonzero, 4);
  EXPECT_EQ(cost.selection().rows.size(), 4u);
  EXPECT_EQ(cost.selection().count, 2);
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
  std::array<std::vector<double>, 1> jet, fd;
  ASSERT_TRUE(JetGradient(cost, std::array<std::span<const double>, 1>{logits}, &jet_value, &jet));
  ASSERT_TRUE(
      test::CentralDifferences(cost, std::array<std::span<const double>, 1>{logits}, 1e-6, &fd));

  std::vector<double> gradient;
  const double value = NodeGradient(cost, cost.selection(), logits, static_cast<int>(pairs.size()),
                                    kModes * kClasses, &gradient);
  EXPECT_NEAR(value, jet_value, 1e-12 * std::max(1.0, jet_value)) << Cost::kName;
  EXPECT_GT(MaxAbs(jet[0]), 0.0);
  EXPECT_LT(MaxError(gradient, jet[0]), 1e-12) << Cost::kName;
  EXPECT_LT(MaxError(gradient, fd[0]), 1e-7) << Cost::kName;
}

TEST(RowCostLossTest, ClassCostsMatchJetGradientsAndDifferencesOfTheirFunctors) {
  ExpectClassLossMatchesFunctor<ClosestDistanceCost>(6);
  ExpectClassLossMatchesFunctor<DirectionOfMovementCost>(7);
  ExpectClassLossMatchesFunctor<InteractionTypeCost>(8);
}

// The node on a float tape (values widened, evaluated in double) against the
// double functor and the double node: values to float rounding of the
// result, gradients to float rounding of the inputs.
template <typename Cost>
void ExpectFloatNodeAgrees(const Cost& cost, const typename Cost::Selection& selection,
                           const std::vector<double>& values, int rows, int cols,
                           double functor_value) {
  std::vector<double> gradient;
  NodeGradient(cost, selection, values, rows, cols, &gradient);
  Tape<float> tape;
  std::vector<float> valuesf(values.begin(), values.end()), gradientf(values.size(), 0.0f);
  const Var<float> loss =
      RowCostLoss(cost, selection, tape.Parameter(valuesf.data(), gradientf.data(), rows, cols));
  tape.Backward(loss);
  EXPECT_NEAR(loss.value()[0], functor_value, 1e-6 * std::max(1.0, functor_value)) << Cost::kName;
  for (size_t i = 0; i < gradient.size(); ++i) {
    ASSERT_NEAR(gradientf[i], gradient[i], 1e-6) << Cost::kName << " " << i;
  }
}

TEST(RowCostLossTest, FloatTapeAgreesWithTheDoubleFunctor) {
  MainInputs in;
  // The selection of a float tape is taken on its float values.
  const std::vector<float> regf(in.reg.begin(), in.reg.end()), clsf(in.cls.begin(), in.cls.end());
  const std::vector<BestMode> best = FindBestModes(in.Truth(), kModes, regf.data());
  const TrajectoryRegressionCost regression(in.Truth(), kModes);
  double expected;
  ASSERT_TRUE(regression(in.reg.data(), &expected));
  ExpectFloatNodeAgrees(regression, regression.Select(best), in.reg, in.num_actors(),
                        kModes * kSteps * 2, expected);
  const ModeConfidenceCost confidence(in.Truth(), kModes);
  ASSERT_TRUE(confidence(in.reg.data(), in.cls.data(), &expected));
  ExpectFloatNodeAgrees(confidence, confidence.Select(best, regf.data(), clsf.data()), in.cls,
                        in.num_actors(), kModes, expected);
  std::vector<int> labels(6);
  for (int p = 0; p < 6; ++p) labels[p] = p % ClosestDistanceCost::kNumClasses;
  const ClosestDistanceCost cd(Pairs(labels), kModes);
  const std::vector<double> logits =
      Uniform(6 * kModes * ClosestDistanceCost::kNumClasses, 9, -4, 4);
  ASSERT_TRUE(cd(logits.data(), &expected));
  ExpectFloatNodeAgrees(cd, cd.selection(), logits, 6, kModes * ClosestDistanceCost::kNumClasses,
                        expected);
}

TEST(RowCostLossTest, WithoutRecordingTheValueIsTheFunctorsAndNothingIsRecorded) {
  MainInputs in;
  const TrajectoryRegressionCost cost(in.Truth(), kModes);
  double expected;
  ASSERT_TRUE(cost(in.reg.data(), &expected));
  Tape<double> tape;
  tape.set_recording(false);
  const Var<double> loss =
      RowCostLoss(cost, cost.Select(Best(in)),
                  tape.Constant(in.num_actors(), kModes * kSteps * 2, in.reg.data()));
  EXPECT_FALSE(loss.requires_grad());
  EXPECT_NEAR(loss.value()[0], expected, 1e-12 * expected);
  EXPECT_EQ(tape.memory().steps, 0);
}

TEST(RowCostLossTest, ANonFiniteRowMakesTheLossNaN) {
  const std::vector<double> labels = {12.0, 3.5, 0.5, 7.0, 20.0, 9.25};
  const RangeGapCost cost(Pairs(labels), kModes);
  std::vector<double> rg(6 * kModes, 1.0), gradient;
  rg[0 * kModes + 3] = std::numeric_limits<double>::infinity();  // pair 0's k* output
  EXPECT_TRUE(std::isnan(NodeGradient(cost, cost.selection(), rg, 6, kModes, &gradient)));
  double value;
  EXPECT_FALSE(cost(rg.data(), &value));
}

TEST(RowCostLossTest, TermsWithoutRowsAreConstantZeros) {
  // No valid future anywhere: no regression or hinge term; no scored pair.
  const std::vector<float> future(2 * kSteps * 2, 1.0f), valid(2 * kSteps, 0.0f);
  const FutureTruth truth(2, kSteps, future.data(), valid.data());
  Tape<double> tape;
  std::vector<double> reg(2 * kModes * kSteps * 2, 0.5), cls(2 * kModes, 0.0), rg(kModes, 1.0);
  std::vector<double> d_reg, d_cls, d_rg;
  const Var<double> vr = Leaf(&tape, &reg, &d_reg, 2, kModes * kSteps * 2);
  const Var<double> vc = Leaf(&tape, &cls, &d_cls, 2, kModes);
  const Var<double> vg = Leaf(&tape, &rg, &d_rg, 1, kModes);
  const std::vector<BestMode> best = FindBestModes(truth, kModes, reg.data());
  const TrajectoryRegressionCost regression(truth, kModes);
  const ModeConfidenceCost confidence(truth, kModes);
  const RangeGapCost range_gap(std::vector<RangeGapPair>{{0, 2, false, 3.0}}, kModes);
  EXPECT_EQ(regression.Select(best).count, 0);
  EXPECT_EQ(confidence.Select(best, reg.data(), cls.data()).count, 0);
  EXPECT_EQ(range_gap.selection().count, 0);
  for (const Var<double>& loss :
       {RowCostLoss(regression, regression.Select(best), vr),
        RowCostLoss(confidence, confidence.Select(best, reg.data(), cls.data()), vc),
        RowCostLoss(range_gap, range_gap.selection(), vg)}) {
    EXPECT_EQ(loss.rows(), 1);
    EXPECT_EQ(loss.cols(), 1);
    EXPECT_EQ(loss.value()[0], 0.0);
    EXPECT_FALSE(loss.requires_grad());
  }
}

}  // namespace
}  // namespace ssli::losses
