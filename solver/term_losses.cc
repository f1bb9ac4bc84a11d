#include "solver/term_losses.h"

#include "losses/mode_confidence_cost.h"
#include "losses/pretext_costs.h"
#include "losses/row_cost_loss.h"
#include "losses/trajectory_regression_cost.h"

namespace ssli::solver {

std::array<TermLoss, losses::kNumMainLossTerms> MainLoss(const nets::NetOutputs<float>& out,
                                                         const losses::FutureTruth& truth,
                                                         const std::vector<losses::BestMode>& best,
                                                         int num_modes) {
  static_assert(losses::kNumMainLossTerms == 2, "the main loss is regression + confidence");
  CHECK_EQ(out.reg.rows(), truth.num_actors());
  CHECK_EQ(out.reg.cols(), num_modes * truth.num_steps() * 2);
  CHECK_EQ(out.cls.rows(), truth.num_actors());
  CHECK_EQ(out.cls.cols(), num_modes);
  const losses::TrajectoryRegressionCost regression(truth, num_modes);
  const losses::TrajectoryRegressionCost::Selection regression_rows = regression.Select(best);
  const losses::ModeConfidenceCost confidence(truth, num_modes);
  const losses::ModeConfidenceCost::Selection confidence_rows =
      confidence.Select(best, out.reg.value(), out.cls.value());
  return {
      TermLoss{losses::RowCostLoss(regression, regression_rows, out.reg), regression_rows.count},
      TermLoss{losses::RowCostLoss(confidence, confidence_rows, out.cls), confidence_rows.count}};
}

TermLoss PretextLoss(int task, const nets::Var<float>& output,
                     const std::vector<nets::ActorPair>& pairs,
                     const std::vector<interact::PretextLabels>& labels,
                     const std::vector<losses::BestMode>& best, int num_modes) {
  const interact::PretextTask which = interact::kPretextTasks[task].task;
  TermLoss term;
  losses::VisitPretextCost(which, [&]<typename Cost>() {
    const Cost cost(losses::TaskPairs<typename Cost::Pair>(which, pairs, labels, best), num_modes);
    CHECK_EQ(output.rows(), static_cast<int>(pairs.size()));
    CHECK_EQ(output.cols(), num_modes * interact::kPretextTasks[task].outputs);
    term.loss = losses::RowCostLoss(cost, cost.selection(), output);
    term.count = cost.selection().count;
  });
  return term;
}

}  // namespace ssli::solver
