#include "solver/pretext_loss.h"

#include <set>

#include "losses/pretext_costs.h"
#include "losses/pretext_pair.h"
#include "losses/tape_losses.h"

namespace ssli::solver {

using nets::Var;

// The loss of pretext task `task` on its head's output: each pair scored on
// its target's best mode, with the task's label and mask.
Var<float> PretextLoss(int task, const Var<float>& output,
                       const std::vector<nets::ActorPair>& pairs,
                       const std::vector<interact::PretextLabels>& labels,
                       const std::vector<losses::BestMode>& best, int num_modes, bool* any_scored,
                       int64_t* scored_targets) {
  auto scored_somewhere = [scored_targets](const auto& scored) {
    std::set<int> targets;
    for (const auto& p : scored) {
      if (losses::IsScored(p)) targets.insert(p.target);
    }
    if (scored_targets != nullptr) *scored_targets = static_cast<int64_t>(targets.size());
    return !targets.empty();
  };
  const interact::PretextTaskInfo& info = interact::kPretextTasks[task];
  if (info.label_kind == interact::LabelKind::kRegression) {
    const std::vector<losses::RangeGapPair> scored =
        losses::TaskPairs<losses::RangeGapPair>(info.task, pairs, labels, best);
    *any_scored = scored_somewhere(scored);
    return losses::RangeGapLoss(output, scored, num_modes);
  }
  const std::vector<losses::ClassPair> scored =
      losses::TaskPairs<losses::ClassPair>(info.task, pairs, labels, best);
  *any_scored = scored_somewhere(scored);
  return losses::PretextClassLoss(output, scored, num_modes, info.outputs);
}

}  // namespace ssli::solver
