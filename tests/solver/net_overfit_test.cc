// The tiny committed fixture (the five real samples, labeled) overfits: with
// the paper's Adam settings (lr 1e-3, every scene in each batch) a
// width-32 network trained on every SPEC §6 term brings the full-batch
// training loss down by at least 10x within 300 steps.
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "solver/adam_solver.h"
#include "tests/solver/net_test_util.h"

namespace ssli::solver {
namespace {

class NetOverfitTest : public test::LabeledSamplesTest {};

TEST_F(NetOverfitTest, TrainingLossFallsTenfoldWithinABoundedNumberOfSteps) {
  constexpr int kMaxSteps = 300;
  test::NetUnderTest t(test::VariantConfig("baseline", "all", /*width=*/32), &cache_, 1);
  const std::vector<int64_t> all = {0, 1, 2, 3, 4};
  ObjectiveEvaluation before, after;
  ASSERT_TRUE(t.objective->Evaluate(all, t.params.values(), &before, nullptr));

  AdamOptions options;  // paper defaults: lr 1e-3, betas 0.9 / 0.999
  options.batch_size = 5;
  options.max_epochs = kMaxSteps;
  options.seed = 1;
  AdamState state;
  TrainingSummary summary;
  std::vector<float> params = t.Values();
  SolveAdam(options, t.objective.get(), params.data(), &state, &summary);
  ASSERT_EQ(summary.termination_type, TerminationType::kCompleted) << summary.message;
  ASSERT_EQ(summary.num_accepted, kMaxSteps);
  ASSERT_TRUE(t.objective->Evaluate(all, params.data(), &after, nullptr));

  std::string terms;
  for (size_t i = 0; i < after.terms.size(); ++i) {
    terms += t.objective->TermNames()[i] + " " + std::to_string(before.terms[i]) + " -> " +
             std::to_string(after.terms[i]) + "; ";
  }
  EXPECT_LE(after.total, before.total / 10) << terms;
  // The main regression term itself is learned, not only the easy pretext terms.
  EXPECT_LE(after.terms[0], before.terms[0] / 5) << terms;
}

}  // namespace
}  // namespace ssli::solver
