#include "solver/adam_solver.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <set>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/solver/toy_objectives.h"

namespace ssli::solver {
namespace {

using test::LinearRegressionObjective;
using test::NonFiniteInjector;
using test::RosenbrockObjective;
using ::testing::HasSubstr;

bool SameBits(const std::vector<float>& a, const std::vector<float>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(float)) == 0;
}

TEST(AdamSolverTest, LinearRegressionReachesTheKnownOptimum) {
  LinearRegressionObjective objective(64, 3);
  AdamOptions options;
  options.learning_rate = 0.01;
  options.decayed_learning_rate = 0.001;
  options.decay_at_epoch = 150;
  options.batch_size = 8;
  options.max_epochs = 200;
  std::vector<float> p(4, 0.0f);
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  ASSERT_EQ(summary.termination_type, TerminationType::kCompleted) << summary.message;
  EXPECT_THAT(summary.message, HasSubstr("completed 200 epochs"));
  EXPECT_EQ(summary.records.size(), 200u * 8u);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(p[k], LinearRegressionObjective::kWeights[k], 1e-4);
  EXPECT_NEAR(p[3], LinearRegressionObjective::kBias, 1e-4);
  EXPECT_LT(summary.records.back().loss, 1e-6);
  EXPECT_GT(summary.records.front().loss, 1e3 * summary.records.back().loss);
  // The step decay: epochs < 150 at 0.01, the rest at 0.001.
  for (const IterationRecord& r : summary.records) {
    ASSERT_EQ(r.learning_rate, r.epoch < 150 ? 0.01 : 0.001) << r.iteration;
  }
}

TEST(AdamSolverTest, RosenbrockConvergesToItsMinimum) {
  RosenbrockObjective objective;
  AdamOptions options;
  options.learning_rate = 0.02;
  options.decayed_learning_rate = 0.002;
  options.decay_at_iteration = 6000;
  options.batch_size = 1;
  options.max_epochs = 10000;
  std::vector<float> p = {-1.2f, 1.0f};
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  ASSERT_EQ(summary.termination_type, TerminationType::kCompleted) << summary.message;
  EXPECT_NEAR(p[0], 1.0, 1e-4);
  EXPECT_NEAR(p[1], 1.0, 2e-4);
  EXPECT_LT(summary.records.back().loss, 1e-8);
  // Two named terms summing to the total; per-block norms of a 2-vector.
  const IterationRecord& r = summary.records[10];
  ASSERT_EQ(r.terms.size(), 2u);
  EXPECT_NEAR(r.terms[0] + r.terms[1], r.loss, 1e-12);
  ASSERT_EQ(r.block_gradient_norms.size(), 2u);
  EXPECT_NEAR(std::hypot(r.block_gradient_norms[0], r.block_gradient_norms[1]), r.gradient_norm,
              1e-9 * r.gradient_norm);
}

TEST(AdamSolverTest, FirstIterationIsOneHandComputedAdamStep) {
  RosenbrockObjective objective;
  AdamOptions options;
  options.batch_size = 1;
  options.max_iterations = 1;
  options.max_epochs = 5;
  std::vector<float> p = {-1.2f, 1.0f};
  const double x = p[0], y = p[1];
  const double g[2] = {-2 * (1 - x) - 400 * x * (y - x * x), 200 * (y - x * x)};
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kCompleted);
  EXPECT_THAT(summary.message, HasSubstr("max_iterations = 1"));
  // t = 1: p -= lr * g / (|g| + eps) = lr * sign(g).
  EXPECT_NEAR(p[0], x - 1e-3 * g[0] / (std::abs(g[0]) + 1e-8), 2.5e-7);
  EXPECT_NEAR(p[1], y - 1e-3 * g[1] / (std::abs(g[1]) + 1e-8), 2.5e-7);
  EXPECT_EQ(state.adam_step, 1);
  EXPECT_EQ(state.iteration, 1);
}

TEST(AdamSolverTest, EpochsVisitEverySampleOnceInShuffledBatches) {
  LinearRegressionObjective objective(23, 1);
  AdamOptions options;
  options.batch_size = 5;
  options.max_epochs = 3;
  std::vector<float> p(4, 0.0f);
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  ASSERT_EQ(summary.batches_per_epoch, 5);
  ASSERT_EQ(objective.batches().size(), 15u);
  std::vector<std::vector<int64_t>> epochs(3);
  for (int b = 0; b < 15; ++b) {
    EXPECT_EQ(objective.batches()[b].size(), b % 5 == 4 ? 3u : 5u);  // 5+5+5+5+3
    const auto& batch = objective.batches()[b];
    epochs[b / 5].insert(epochs[b / 5].end(), batch.begin(), batch.end());
    EXPECT_EQ(summary.records[b].end_of_epoch, b % 5 == 4);
    EXPECT_EQ(summary.records[b].epoch, b / 5);
  }
  for (const auto& order : epochs) {
    std::vector<int64_t> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < 23; ++i) EXPECT_EQ(sorted[i], i);
  }
  EXPECT_NE(epochs[0], epochs[1]);
  EXPECT_NE(epochs[1], epochs[2]);
}

TEST(AdamSolverTest, UnshuffledDropLastAndSeedsBehave) {
  LinearRegressionObjective a(23, 1);
  AdamOptions options;
  options.batch_size = 5;
  options.shuffle = false;
  options.drop_last_batch = true;
  std::vector<float> p(4, 0.0f);
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &a, p.data(), &state, &summary);
  ASSERT_EQ(a.batches().size(), 4u);  // the partial fifth batch is dropped
  EXPECT_EQ(a.batches()[1], (std::vector<int64_t>{5, 6, 7, 8, 9}));

  // The same seed gives the same order, another seed another one.
  auto first_batch = [](uint64_t seed) {
    LinearRegressionObjective o(23, 1);
    AdamOptions options;
    options.batch_size = 23;
    options.seed = seed;
    std::vector<float> p(4, 0.0f);
    AdamState state;
    TrainingSummary summary;
    SolveAdam(options, &o, p.data(), &state, &summary);
    return o.batches()[0];
  };
  EXPECT_EQ(first_batch(5), first_batch(5));
  EXPECT_NE(first_batch(5), first_batch(6));
}

TEST(AdamSolverTest, LearningRateDecaysAtTheChosenIteration) {
  AdamOptions options;
  options.decay_at_iteration = 7;
  EXPECT_EQ(AdamLearningRate(options, 6, 0), 1e-3);
  EXPECT_EQ(AdamLearningRate(options, 7, 0), 1e-4);
  options.decay_at_iteration = -1;
  options.decay_at_epoch = 2;
  EXPECT_EQ(AdamLearningRate(options, 1000, 1), 1e-3);
  EXPECT_EQ(AdamLearningRate(options, 0, 2), 1e-4);

  LinearRegressionObjective objective(10, 1);
  options = AdamOptions();
  options.batch_size = 1;
  options.decay_at_iteration = 7;
  std::vector<float> p(4, 0.0f);
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  for (const IterationRecord& r : summary.records) {
    EXPECT_EQ(r.learning_rate, r.iteration <= 7 ? 1e-3 : 1e-4) << r.iteration;
  }
}

class CountingCallback : public IterationCallback {
 public:
  CountingCallback(int64_t stop_at, CallbackReturnType action)
      : stop_at_(stop_at), action_(action) {}
  CallbackReturnType operator()(const IterationContext& c) override {
    ++calls;
    last_iteration = c.record.iteration;
    EXPECT_EQ(c.state->iteration, c.record.iteration);
    EXPECT_EQ(c.num_parameters, 4);
    if (c.record.iteration < stop_at_) return CallbackReturnType::kContinue;
    *c.message = "stopped by the test";
    return action_;
  }
  int calls = 0;
  int64_t last_iteration = 0;

 private:
  int64_t stop_at_;
  CallbackReturnType action_;
};

TEST(AdamSolverTest, CallbacksCanTerminateOrAbortTheRun) {
  for (CallbackReturnType action : {CallbackReturnType::kTerminate, CallbackReturnType::kAbort}) {
    LinearRegressionObjective objective(20, 1);
    CountingCallback callback(5, action);
    AdamOptions options;
    options.batch_size = 2;
    options.max_epochs = 10;
    options.callbacks = {&callback};
    std::vector<float> p(4, 0.0f);
    AdamState state;
    TrainingSummary summary;
    SolveAdam(options, &objective, p.data(), &state, &summary);
    EXPECT_EQ(summary.termination_type, action == CallbackReturnType::kTerminate
                                            ? TerminationType::kUserSuccess
                                            : TerminationType::kUserFailure);
    EXPECT_EQ(summary.message, "stopped by the test");
    EXPECT_EQ(callback.calls, 5);
    EXPECT_EQ(summary.records.size(), 5u);
    EXPECT_EQ(state.iteration, 5);
  }
}

TEST(AdamSolverTest, ARejectedStepLeavesParametersAndMomentsUnchanged) {
  LinearRegressionObjective inner(12, 1);
  NonFiniteInjector objective(&inner);
  objective.nan_loss_calls = {3};
  objective.inf_gradient_calls = {6};
  objective.failing_calls = {8};
  AdamOptions options;
  options.batch_size = 3;
  options.max_epochs = 3;
  std::vector<float> p = {0.1f, 0.2f, 0.3f, 0.4f};
  AdamState state;
  TrainingSummary summary;
  std::vector<std::vector<float>> params_after, m_after;
  struct Snapshot : IterationCallback {
    std::vector<std::vector<float>>* params;
    std::vector<std::vector<float>>* moments;
    CallbackReturnType operator()(const IterationContext& c) override {
      params->emplace_back(c.parameters, c.parameters + c.num_parameters);
      moments->push_back(c.state->first_moment);
      return CallbackReturnType::kContinue;
    }
  } snapshot;
  snapshot.params = &params_after;
  snapshot.moments = &m_after;
  options.callbacks = {&snapshot};
  SolveAdam(options, &objective, p.data(), &state, &summary);
  ASSERT_EQ(summary.termination_type, TerminationType::kCompleted) << summary.message;
  ASSERT_EQ(summary.records.size(), 12u);
  EXPECT_EQ(summary.num_rejected, 3);
  EXPECT_EQ(summary.num_accepted, 9);
  EXPECT_EQ(state.total_nonfinite, 3);
  EXPECT_EQ(state.adam_step, 9);
  for (int i : {3, 6, 8}) {
    EXPECT_FALSE(summary.records[i].accepted) << i;
    EXPECT_TRUE(SameBits(params_after[i], params_after[i - 1])) << i;
    EXPECT_TRUE(SameBits(m_after[i], m_after[i - 1])) << i;
  }
  EXPECT_TRUE(summary.records[4].accepted);
  EXPECT_FALSE(SameBits(params_after[4], params_after[3]));
  EXPECT_TRUE(std::isnan(summary.records[3].loss));
  EXPECT_TRUE(std::isnan(summary.records[8].gradient_norm));  // Evaluate failed
  for (float v : p) EXPECT_TRUE(std::isfinite(v));
  EXPECT_THAT(summary.FullReport(), HasSubstr("accepted / rejected        9 / 3"));
}

TEST(AdamSolverTest, ConsecutiveNonFiniteStepsEndTheRunWithTheReason) {
  LinearRegressionObjective inner(40, 1);
  NonFiniteInjector objective(&inner);
  objective.nan_loss_calls = {1};  // an isolated one, then a run of them
  objective.nan_loss_from_call = 5;
  AdamOptions options;
  options.batch_size = 4;
  options.max_epochs = 10;
  options.max_consecutive_nonfinite = 3;
  std::vector<float> p(4, 0.5f);
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  EXPECT_EQ(summary.termination_type, TerminationType::kFailure);
  EXPECT_FALSE(summary.IsSolutionUsable());
  EXPECT_THAT(summary.message, HasSubstr("3 consecutive non-finite evaluations"));
  EXPECT_THAT(summary.message, HasSubstr("the last at iteration 8"));
  EXPECT_EQ(objective.calls(), 8);  // calls 5, 6, 7 rejected, then stop
  EXPECT_EQ(summary.num_rejected, 4);
  EXPECT_EQ(state.adam_step, 4);  // calls 0, 2, 3, 4
  for (float v : p) EXPECT_TRUE(std::isfinite(v));
}

TEST(AdamSolverTest, InvalidOptionsStateAndEmptyDataFailBeforeAnyEvaluation) {
  LinearRegressionObjective objective(10, 1);
  std::vector<float> p(4, 1.0f);
  const std::vector<float> original = p;
  {
    AdamOptions options;
    options.beta1 = 2;
    AdamState state;
    TrainingSummary summary;
    SolveAdam(options, &objective, p.data(), &state, &summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kFailure);
    EXPECT_THAT(summary.message, HasSubstr("AdamOptions.beta1 = 2"));
  }
  {
    AdamState state;
    state.initialized = true;
    state.first_moment.assign(3, 0.0f);
    state.second_moment.assign(3, 0.0f);
    TrainingSummary summary;
    SolveAdam(AdamOptions(), &objective, p.data(), &state, &summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kFailure);
    EXPECT_THAT(summary.message, HasSubstr("3 / 3 moments for an objective with 4 parameters"));
  }
  {
    LinearRegressionObjective empty(0, 1);
    AdamState state;
    TrainingSummary summary;
    SolveAdam(AdamOptions(), &empty, p.data(), &state, &summary);
    EXPECT_EQ(summary.termination_type, TerminationType::kFailure);
    EXPECT_THAT(summary.message, HasSubstr("empty training set"));
  }
  {
    AdamOptions options;
    options.drop_last_batch = true;  // 10 samples, batch 32
    AdamState state;
    TrainingSummary summary;
    SolveAdam(options, &objective, p.data(), &state, &summary);
    EXPECT_THAT(summary.message, HasSubstr("no batch of 32 (drop_last_batch)"));
  }
  EXPECT_EQ(objective.calls(), 0);
  EXPECT_TRUE(SameBits(p, original));
}

TEST(AdamSolverTest, ReportsNameTermsBlocksAndSumPhaseTimes) {
  LinearRegressionObjective objective(12, 1);
  AdamOptions options;
  options.batch_size = 4;
  options.max_epochs = 2;
  std::vector<float> p(4, 0.0f);
  AdamState state;
  TrainingSummary summary;
  SolveAdam(options, &objective, p.data(), &state, &summary);
  ASSERT_EQ(summary.records.size(), 6u);
  // The objective reports 1 / 2 / 3 ms per call.
  EXPECT_NEAR(summary.total_times.data, 0.006, 1e-12);
  EXPECT_NEAR(summary.total_times.forward, 0.012, 1e-12);
  EXPECT_NEAR(summary.total_times.backward, 0.018, 1e-12);
  EXPECT_EQ(summary.block_names, (std::vector<std::string>{"weights", "bias"}));
  const std::string full = summary.FullReport();
  for (const char* needle :
       {"Termination: COMPLETED", "Reason:      completed 2 epochs (6 iterations)", "squared_error",
        "weights", "bias", "parameter blocks           2 (weights 3, bias 1)",
        "batches per epoch          3", "learning_rate              0.001", "forward", "backward",
        "update", "throughput", "Loss per epoch"}) {
    EXPECT_THAT(full, HasSubstr(needle));
  }
  EXPECT_THAT(summary.BriefReport(), HasSubstr("COMPLETED, 6 iterations (6 accepted, 0 rejected)"));
}

}  // namespace
}  // namespace ssli::solver
