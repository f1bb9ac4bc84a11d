// The pretext tasks (docs/design.md §4-§6) declared in one table: every
// other place -- the labels of a pair, the cache's label fields, the
// network's heads and parameter blocks, `--pretext`, the loss terms, the
// training log -- iterates over kPretextTasks or indexes by PretextTask.
//
// A row gives a task's short name ("rg": `--pretext`, the head's parameter
// block "pretext_rg", the learned weight "task_weights.rg", run-file keys),
// its cost name (the cost functor's kName in losses/, the training log's
// term), the head's outputs per mode (1 for a regression, the class count
// for a classification), the label kind (what PretextLabels stores: metres
// or a class id) and the value a label holds before it is computed (kept in
// caches as written, so it is part of the file format).
//
// Adding a task: a row here (and its enumerator), its label rule
// (interact/pretext_labels.cc), its cost functor (losses/) and its entry in
// losses/pretext_costs.h; see docs/design.md §6 "Adding a pretext task".
//
//   for (const PretextTaskInfo& task : kPretextTasks) std::cout << task.short_name;
//   int classes = TaskInfo(PretextTask::kClosestDistance).outputs;   // 4
#pragma once

#include <array>

#include "interact/label_classes.h"

namespace ssli::interact {

// The order of the table, of the network's heads and of the loss terms.
enum class PretextTask : int {
  kRangeGap = 0,
  kClosestDistance,
  kDirectionOfMovement,
  kTypeOfInteraction,
};

enum class LabelKind : int {
  kRegression,  // PretextLabels value: a real target (metres), Smooth-L1
  kClass,       // value: a class id in [0, outputs), cross-entropy
};

struct PretextTaskInfo {
  PretextTask task;
  const char* short_name;  // "rg"
  const char* cost_name;   // "range_gap": the cost functor's kName
  int outputs;             // head outputs per mode
  LabelKind label_kind;
  const char* head_block;  // the network's parameter block, "pretext_" + short_name
  double unset_value;      // a label's value before it is computed
};

inline constexpr std::array kPretextTasks = {
    PretextTaskInfo{PretextTask::kRangeGap, "rg", "range_gap", 1, LabelKind::kRegression,
                    "pretext_rg", 0.0},
    PretextTaskInfo{PretextTask::kClosestDistance, "cd", "closest_distance", kNumCdClasses,
                    LabelKind::kClass, "pretext_cd", 0.0},
    PretextTaskInfo{PretextTask::kDirectionOfMovement, "dm", "direction_of_movement", kNumDmClasses,
                    LabelKind::kClass, "pretext_dm", kDmSteady},
    PretextTaskInfo{PretextTask::kTypeOfInteraction, "ti", "interaction_type", kNumInteractions,
                    LabelKind::kClass, "pretext_ti", static_cast<int>(Interaction::kWeak)},
};
inline constexpr int kNumPretextTasks = static_cast<int>(kPretextTasks.size());

namespace internal {
constexpr bool RowsInEnumOrder() {
  for (int t = 0; t < kNumPretextTasks; ++t) {
    if (static_cast<int>(kPretextTasks[t].task) != t) return false;
  }
  return true;
}
}  // namespace internal
static_assert(internal::RowsInEnumOrder(), "kPretextTasks rows must follow PretextTask");

constexpr const PretextTaskInfo& TaskInfo(PretextTask task) {
  return kPretextTasks[static_cast<int>(task)];
}
constexpr PretextTask TaskAt(int index) { return kPretextTasks[index].task; }
// "rg", "cd", "dm", "ti".
constexpr const char* PretextTaskName(PretextTask task) { return TaskInfo(task).short_name; }

}  // namespace ssli::interact
