// Learned task weights (NetConfig::task_weighting = kUncertainty, Kendall,
// Gal & Cipolla 2018): the task_weights block and its place in the layout,
// the weighted pretext total exp(-s_t) lambda_t L_t + s_t, and its gradient
// (SsliNet::BackwardPretext) against finite differences in double, for the
// s_t and for the network blocks the pretext terms reach.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "nets/ops_basic.h"
#include "nets/ssli_net.h"
#include "tests/nets/gradient_check.h"
#include "tests/nets/model_fixture.h"

namespace ssli::nets {
namespace {

NetConfig Learned(NetConfig config) {
  config.task_weighting = TaskWeighting::kUncertainty;
  return config;
}

// sum(R .* v) for a fixed random R: an O(1) scalar of any output.
template <typename T>
Var<T> Weighted(const Var<T>& v, uint64_t seed) {
  const double scale = 1.0 / std::sqrt(static_cast<double>(std::max<int64_t>(v.size(), 1)));
  const test::TestMatrix r = test::RandomMatrix(v.rows(), v.cols(), seed, -scale, scale);
  return Sum(Mul(v, v.tape()->Constant(v.rows(), v.cols(), r.values.data())));
}

TEST(TaskWeightsLayoutTest, BlockComesLastWithOneZeroParameterPerHead) {
  NetConfig fixed;
  fixed.pretext = {true, false, true, false};
  const SsliNet a(fixed), b(Learned(fixed));
  ASSERT_EQ(a.layout().blocks().size(), static_cast<size_t>(kNumNetBlocks));
  ASSERT_EQ(b.layout().blocks().size(), static_cast<size_t>(kNumNetBlocks) + 1);
  EXPECT_FALSE(a.has_task_weights());
  EXPECT_TRUE(b.has_task_weights());
  EXPECT_EQ(a.layout().FindBlock("task_weights"), -1);
  // Every other block and parameter exactly where it is without learned weights.
  for (int i = 0; i < kNumNetBlocks; ++i) {
    EXPECT_EQ(b.layout().blocks()[i].name, a.layout().blocks()[i].name);
    EXPECT_EQ(b.layout().blocks()[i].offset, a.layout().blocks()[i].offset);
    EXPECT_EQ(b.layout().blocks()[i].size, a.layout().blocks()[i].size);
  }
  const ParameterBlock& block = b.layout().blocks()[kTaskWeightsBlock];
  EXPECT_EQ(block.name, "task_weights");
  EXPECT_EQ(block.offset, a.layout().size());
  EXPECT_EQ(block.size, 2);  // rg and dm
  EXPECT_EQ(b.layout().size(), a.layout().size() + 2);
  EXPECT_EQ(b.layout().FindParameter("task_weights.rg"),
            b.task_log_variance(static_cast<int>(interact::PretextTask::kRangeGap)).index);
  EXPECT_EQ(
      b.layout().FindParameter("task_weights.dm"),
      b.task_log_variance(static_cast<int>(interact::PretextTask::kDirectionOfMovement)).index);
  EXPECT_FALSE(
      b.task_log_variance(static_cast<int>(interact::PretextTask::kClosestDistance)).valid());
  EXPECT_FALSE(a.task_log_variance(0).valid());
  EXPECT_EQ(b.layout().info(b.task_log_variance(0)).offset, block.offset);

  // Same seed, same values for every shared parameter; s_t = 0 (weight 1).
  Parameters<float> pa(a.layout()), pb(b.layout());
  pa.Initialize(5);
  pb.Initialize(5);
  for (int64_t i = 0; i < pa.size(); ++i) ASSERT_EQ(pb.values()[i], pa.values()[i]) << i;
  EXPECT_EQ(pb.values()[block.offset], 0.0f);
  EXPECT_EQ(pb.values()[block.offset + 1], 0.0f);
  EXPECT_EQ(b.TaskWeight(pb, 0), 1.0);
  EXPECT_EQ(a.TaskWeight(pa, 0), 1.0);
}

TEST(TaskWeightsLayoutTest, NeedsAPretextHead) {
  std::string error;
  EXPECT_FALSE(Learned(NetConfig{}).IsValid(&error));
  EXPECT_NE(error.find("needs at least one pretext head"), std::string::npos) << error;
  TaskWeighting w = TaskWeighting::kFixed;
  EXPECT_TRUE(ParseTaskWeighting("uncertainty", &w));
  EXPECT_EQ(w, TaskWeighting::kUncertainty);
  EXPECT_TRUE(ParseTaskWeighting("fixed", &w));
  EXPECT_EQ(w, TaskWeighting::kFixed);
  EXPECT_FALSE(ParseTaskWeighting("gradnorm", &w));
  EXPECT_STREQ(NetBlockName(kTaskWeightsBlock), "task_weights");
  EXPECT_TRUE(SsliNet::PretextGradientMask().Allows(kTaskWeightsBlock));
}

class TaskWeightsGradientTest : public ::testing::Test {
 protected:
  TaskWeightsGradientTest() : net_(Learned(test::SmallConfig())), params_(net_.layout()) {
    tb_.Add(test::SmallScene(3, 30, 81));
    tb_.Add(test::SmallScene(4, 30, 82));
    tb_.Collate();
    test::RandomizeParameters(83, &params_);
    // Distinct weights, above and below 1.
    const double s[interact::kNumPretextTasks] = {0.3, -0.5, 0.8, -0.2};
    for (int t = 0; t < interact::kNumPretextTasks; ++t) {
      params_.values()[net_.layout().info(net_.task_log_variance(t)).offset] = s[t];
    }
  }

  double LogVariance(int task) const {
    return params_.values()[net_.layout().info(net_.task_log_variance(task)).offset];
  }

  // The main stand-in loss and the four pretext terms of one forward pass.
  struct Losses {
    Var<double> main;
    std::vector<PretextTerm<double>> pretext;
  };
  Losses Forward(Tape<double>* tape) const {
    const NetOutputs<double> out = net_.Forward(params_, tb_.batch, tb_.pairs, tape);
    Losses l;
    // Not cls: the header detaches the endpoints its confidence branch reads
    // (LaneGCN), so cls's tape gradient is not its total derivative.
    l.main = Weighted(out.reg, 1);
    for (int t = 0; t < interact::kNumPretextTasks; ++t) {
      PretextTerm<double> term;
      term.task = t;
      term.loss = Weighted(out.pretext[t], 3 + t);
      term.lambda = kLambda[t];
      l.pretext.push_back(term);
    }
    return l;
  }
  double Total() const {
    Tape<double> tape;
    tape.set_recording(false);
    const Losses l = Forward(&tape);
    return l.main.value()[0] +
           net_.PretextTotal(params_, std::span<const PretextTerm<double>>(l.pretext));
  }
  // d Total / d (flat parameter i) by a fourth-order central difference.
  double FiniteDifference(int64_t i, double h) {
    double* v = params_.values() + i;
    const double x0 = *v;
    const double offsets[4] = {2 * h, h, -h, -2 * h};
    double l[4];
    for (int j = 0; j < 4; ++j) {
      *v = x0 + offsets[j];
      l[j] = Total();
    }
    *v = x0;
    return (-l[0] + 8 * l[1] - 8 * l[2] + l[3]) / (12 * h);
  }

  static constexpr double kLambda[interact::kNumPretextTasks] = {1.0, 0.5, 2.0, 1.5};
  test::TestBatch tb_;
  SsliNet net_;
  Parameters<double> params_;
};

TEST_F(TaskWeightsGradientTest, TotalIsTheUncertaintyWeightedSum) {
  Tape<double> tape;
  const Losses l = Forward(&tape);
  double expected = 0;
  for (int t = 0; t < interact::kNumPretextTasks; ++t) {
    const double s = LogVariance(t);
    EXPECT_DOUBLE_EQ(net_.TaskWeight(params_, t), std::exp(-s));
    const double term = std::exp(-s) * kLambda[t] * l.pretext[t].loss.value()[0] + s;
    EXPECT_DOUBLE_EQ(net_.WeightedPretextTerm(params_, l.pretext[t]), term);
    expected += term;
  }
  EXPECT_NEAR(net_.PretextTotal(params_, std::span<const PretextTerm<double>>(l.pretext)), expected,
              1e-15);
  // A task without a scored pair adds nothing, not even its s_t.
  PretextTerm<double> unscored = l.pretext[2];
  unscored.scored = false;
  EXPECT_EQ(net_.WeightedPretextTerm(params_, unscored), 0.0);
}

TEST_F(TaskWeightsGradientTest, LogVarianceGradientMatchesFiniteDifferences) {
  params_.ZeroGradients();
  Tape<double> tape;
  const Losses l = Forward(&tape);
  net_.BackwardPretext(&params_, std::span<const PretextTerm<double>>(l.pretext), &tape);
  tape.Backward(l.main);
  for (int t = 0; t < interact::kNumPretextTasks; ++t) {
    const int64_t i = net_.layout().info(net_.task_log_variance(t)).offset;
    const double g = params_.gradients()[i];
    // The analytic derivative, 1 - exp(-s) lambda L ...
    EXPECT_NEAR(g, 1.0 - std::exp(-LogVariance(t)) * kLambda[t] * l.pretext[t].loss.value()[0],
                1e-15);
    // ... is the derivative of the total.
    const double fd = FiniteDifference(i, 1e-4);
    EXPECT_LT(std::abs(fd - g) / std::max({std::abs(fd), std::abs(g), 1e-3}), 1e-8)
        << interact::PretextTaskName(static_cast<interact::PretextTask>(t)) << ": fd " << fd
        << ", analytic " << g;
  }
}

TEST_F(TaskWeightsGradientTest, NetworkGradientUnderLearnedWeightsMatchesFiniteDifferences) {
  params_.ZeroGradients();
  Tape<double> tape;
  const Losses l = Forward(&tape);
  net_.BackwardPretext(&params_, std::span<const PretextTerm<double>>(l.pretext), &tape);
  tape.Backward(l.main);
  // The blocks whose gradient is the total's true partial derivative: A2A
  // and the heads (reached by both losses; the pretext sweep seeded with
  // exp(-s_t) lambda_t) and the header (main loss only). ActorNet, MapNet
  // and M2A see only the main loss by design (SPEC §6 stop-gradient).
  const double h = 5e-6;
  int checked = 0;
  for (int b : {static_cast<int>(kA2ABlock), static_cast<int>(kHeaderBlock),
                static_cast<int>(PretextHeadBlock(interact::PretextTask::kRangeGap)),
                static_cast<int>(PretextHeadBlock(interact::PretextTask::kClosestDistance)),
                static_cast<int>(PretextHeadBlock(interact::PretextTask::kDirectionOfMovement)),
                static_cast<int>(PretextHeadBlock(interact::PretextTask::kTypeOfInteraction))}) {
    const ParameterBlock& block = net_.layout().blocks()[b];
    ASSERT_GT(block.size, 0) << block.name;
    for (int k = 0; k < 8; ++k) {
      const int64_t i = block.offset + (block.size - 1) * k / 7;
      const double g = params_.gradients()[i];
      const double fd = FiniteDifference(i, h);
      EXPECT_LT(std::abs(fd - g) / std::max({std::abs(fd), std::abs(g), 1e-3}), 1e-6)
          << block.name << " [" << i - block.offset << "]: fd " << fd << ", tape " << g;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 6 * 8);
}

TEST_F(TaskWeightsGradientTest, UnscoredTermsLeaveTheirLogVarianceAlone) {
  params_.ZeroGradients();
  Tape<double> tape;
  Losses l = Forward(&tape);
  l.pretext.erase(l.pretext.begin() + 1);  // cd not in the loss at all
  l.pretext[1].scored = false;             // dm without a scored pair
  l.pretext[1].loss = tape.Zeros(1, 1);
  net_.BackwardPretext(&params_, std::span<const PretextTerm<double>>(l.pretext), &tape);
  auto gradient = [&](int task) {
    return params_.gradients()[net_.layout().info(net_.task_log_variance(task)).offset];
  };
  EXPECT_EQ(gradient(static_cast<int>(interact::PretextTask::kClosestDistance)), 0.0);
  EXPECT_EQ(gradient(static_cast<int>(interact::PretextTask::kDirectionOfMovement)), 0.0);
  EXPECT_NE(gradient(static_cast<int>(interact::PretextTask::kRangeGap)), 0.0);
  EXPECT_NE(gradient(static_cast<int>(interact::PretextTask::kTypeOfInteraction)), 0.0);
  EXPECT_EQ(params_.BlockGradientNorm(PretextHeadBlock(interact::PretextTask::kClosestDistance)),
            0.0);
  EXPECT_EQ(
      params_.BlockGradientNorm(PretextHeadBlock(interact::PretextTask::kDirectionOfMovement)),
      0.0);
}

}  // namespace
}  // namespace ssli::nets
