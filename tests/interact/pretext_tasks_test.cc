// The pretext-task table (interact/pretext_tasks.h): the paper's four tasks
// in their fixed order with their names, outputs and label kinds, and the
// labels of a pair indexed by it (interact/pretext_labels.h).
#include "interact/pretext_tasks.h"

#include <string>

#include <gtest/gtest.h>

#include "interact/pretext_labels.h"

namespace ssli::interact {
namespace {

TEST(PretextTasksTest, TableHoldsThePapersFourTasksInOrder) {
  ASSERT_EQ(kNumPretextTasks, 4);
  const std::string short_names[] = {"rg", "cd", "dm", "ti"};
  const std::string cost_names[] = {"range_gap", "closest_distance", "direction_of_movement",
                                    "interaction_type"};
  const int outputs[] = {1, 4, 3, 5};  // docs/design.md §4: RG regresses, CD/DM/TI 4/3/5 classes
  for (int t = 0; t < kNumPretextTasks; ++t) {
    const PretextTaskInfo& task = kPretextTasks[t];
    EXPECT_EQ(static_cast<int>(task.task), t);
    EXPECT_EQ(task.short_name, short_names[t]);
    EXPECT_EQ(task.cost_name, cost_names[t]);
    EXPECT_EQ(task.outputs, outputs[t]);
    EXPECT_EQ(task.head_block, "pretext_" + short_names[t]);
    EXPECT_EQ(task.label_kind, t == 0 ? LabelKind::kRegression : LabelKind::kClass);
    EXPECT_STREQ(PretextTaskName(TaskAt(t)), short_names[t].c_str());
  }
}

TEST(PretextTasksTest, UnsetLabelsHoldTheValuesCachesStore) {
  // Caches written before the table stored DM steady and TI weak for a
  // label never computed; the defaults must stay so.
  const PretextLabels labels;
  EXPECT_EQ(labels[PretextTask::kRangeGap].value, 0.0);
  EXPECT_EQ(labels[PretextTask::kClosestDistance].class_id(), 0);
  EXPECT_EQ(labels[PretextTask::kDirectionOfMovement].class_id(), kDmSteady);
  EXPECT_EQ(labels[PretextTask::kTypeOfInteraction].As<Interaction>(), Interaction::kWeak);
  for (const TaskLabel& label : labels.by_task) EXPECT_FALSE(label.valid);
}

TEST(PretextTasksTest, LabelsAreIndexedByTask) {
  PretextLabels labels;
  labels[PretextTask::kClosestDistance] = {true, 2};
  EXPECT_TRUE(labels.by_task[1].valid);
  EXPECT_EQ(labels.by_task[1].class_id(), 2);
  PretextLabels other = labels;
  EXPECT_EQ(other, labels);
  other[PretextTask::kTypeOfInteraction].valid = true;
  EXPECT_NE(other, labels);
}

}  // namespace
}  // namespace ssli::interact
