// The cost functor of each pretext task (docs/design.md §6), in the order
// of the task table (interact/pretext_tasks.h), and the scored pairs each
// is built from. A new task adds its functor here; the static_asserts
// check the list against the table (count, cost names, class counts).
//
//   VisitPretextCost(PretextTask::kClosestDistance, [&]<typename Cost>() {
//     Cost cost(TaskPairs<typename Cost::Pair>(task, pairs, labels, best), /*num_modes=*/6);
//     cost(logits, &value);
//   });
#pragma once

#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "interact/pretext_labels.h"
#include "interact/pretext_tasks.h"
#include "losses/best_mode.h"
#include "losses/closest_distance_cost.h"
#include "losses/direction_of_movement_cost.h"
#include "losses/interaction_type_cost.h"
#include "losses/pretext_pair.h"
#include "losses/range_gap_cost.h"
#include "nets/ssli_net.h"

namespace ssli::losses {

using PretextCosts =
    std::tuple<RangeGapCost, ClosestDistanceCost, DirectionOfMovementCost, InteractionTypeCost>;

namespace internal {

template <size_t... I>
constexpr bool CostsMatchTable(std::index_sequence<I...>) {
  return ((std::string_view(std::tuple_element_t<I, PretextCosts>::kName) ==
           interact::kPretextTasks[I].cost_name) &&
          ...);
}

template <typename Cost>
constexpr int CostOutputs() {
  if constexpr (requires { Cost::kNumClasses; }) {
    return Cost::kNumClasses;
  } else {
    return 1;
  }
}

template <size_t... I>
constexpr bool OutputsMatchTable(std::index_sequence<I...>) {
  return ((CostOutputs<std::tuple_element_t<I, PretextCosts>>() ==
           interact::kPretextTasks[I].outputs) &&
          ...);
}

template <typename Visitor, size_t... I>
void VisitCost(int task, Visitor&& visitor, std::index_sequence<I...>) {
  ((task == static_cast<int>(I)
        ? (visitor.template operator()<std::tuple_element_t<I, PretextCosts>>(), true)
        : false) ||
   ...);
}

}  // namespace internal

static_assert(std::tuple_size_v<PretextCosts> == interact::kNumPretextTasks,
              "one cost functor per row of kPretextTasks");
static_assert(internal::CostsMatchTable(std::make_index_sequence<interact::kNumPretextTasks>()),
              "each cost functor's kName is its task's cost_name");
static_assert(internal::OutputsMatchTable(std::make_index_sequence<interact::kNumPretextTasks>()),
              "each classification cost has its task's class count");

// Calls visitor.template operator()<Cost>() with `task`'s cost functor type.
template <typename Visitor>
void VisitPretextCost(interact::PretextTask task, Visitor&& visitor) {
  CHECK(static_cast<int>(task) >= 0 && static_cast<int>(task) < interact::kNumPretextTasks);
  internal::VisitCost(static_cast<int>(task), visitor,
                      std::make_index_sequence<interact::kNumPretextTasks>());
}

// The pairs `task`'s cost scores: pair p's target, the target's best mode
// k*_T (SPEC §6: it selects which of the K outputs is scored) and the
// task's label of the pair. labels[p] belongs to pairs[p]; best is indexed
// by actor row (FindBestModes).
template <typename Pair>
std::vector<Pair> TaskPairs(interact::PretextTask task, const std::vector<nets::ActorPair>& pairs,
                            const std::vector<interact::PretextLabels>& labels,
                            const std::vector<BestMode>& best) {
  CHECK_EQ(pairs.size(), labels.size());
  std::vector<Pair> scored(pairs.size());
  for (size_t p = 0; p < pairs.size(); ++p) {
    const interact::TaskLabel& label = labels[p][task];
    scored[p].target = pairs[p].target;
    scored[p].mode = best[pairs[p].target].mode;
    scored[p].valid = label.valid;
    scored[p].label = static_cast<decltype(scored[p].label)>(label.value);
  }
  return scored;
}

}  // namespace ssli::losses
