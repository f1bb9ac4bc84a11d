#include "solver/pretext_loss.h"

#include <set>

#include "losses/pretext_pair.h"
#include "losses/tape_losses.h"

namespace ssli::solver {

using nets::Var;

// The loss of pretext task `task` on its head's output: each pair scored on
// its target's best mode, with the task's label and mask.
Var<float> PretextLoss(int task, const Var<float>& output,
                       const std::vector<nets::ActorPair>& pairs,
                       const std::vector<PretextLabels>& labels,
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
  if (task == static_cast<int>(nets::PretextTask::kRangeGap)) {
    std::vector<losses::RangeGapPair> scored(pairs.size());
    for (size_t p = 0; p < pairs.size(); ++p) {
      scored[p] = {pairs[p].target, best[pairs[p].target].mode, labels[p].rg_valid, labels[p].rg};
    }
    *any_scored = scored_somewhere(scored);
    return losses::RangeGapLoss(output, scored, num_modes);
  }
  std::vector<losses::ClassPair> scored(pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) {
    const PretextLabels& l = labels[p];
    losses::ClassPair& c = scored[p];
    c.target = pairs[p].target;
    c.mode = best[pairs[p].target].mode;
    switch (static_cast<nets::PretextTask>(task)) {
      case nets::PretextTask::kClosestDistance:
        c.valid = l.cd_valid;
        c.label = l.cd;
        break;
      case nets::PretextTask::kDirectionOfMovement:
        c.valid = l.dm_valid;
        c.label = l.dm;
        break;
      default:
        c.valid = l.ti_valid;
        c.label = static_cast<int>(l.ti);
    }
  }
  *any_scored = scored_somewhere(scored);
  return losses::PretextClassLoss(output, scored, num_modes, nets::kPretextOutputs[task]);
}

}  // namespace ssli::solver
