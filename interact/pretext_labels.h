// SPEC §4 pretext pseudo-labels of one interacting pair (T, j): RG, CD, DM,
// TI, each with a validity flag (a label whose steps are missing is masked,
// i.e. not scored). Future steps are 1..30; "common" steps are valid for both.
// Distances are taken between raw city positions (rotation-invariant, and
// decided on the file's numbers exactly at the class edges).
//
//   ssli::interact::PretextLabels labels;
//   ssli::interact::ComputeDistanceLabels(target_future, other_future, options, &labels);
//   TaskLabel& ti = labels[PretextTask::kTypeOfInteraction];
//   ti.value = static_cast<int>(ssli::interact::TypeOfInteraction(intent, relation, approach,
//                                                       target_future, other_future, frame,
//                                                       options));
//   ti.valid = true;
#pragma once

#include <array>
#include <optional>

#include <Eigen/Core>

#include "interact/closest_approach.h"
#include "interact/label_classes.h"
#include "interact/label_options.h"
#include "interact/pretext_tasks.h"
#include "io/scene_tensors.h"

namespace ssli::interact {

// One task's label of a pair.
struct TaskLabel {
  bool valid = false;  // false: masked (its steps are missing), never scored
  double value = 0.0;  // LabelKind::kRegression: the target; kClass: the class id

  int class_id() const { return static_cast<int>(value); }
  // The class id as the task's class enum (e.g. Interaction for TI).
  template <typename Enum>
  Enum As() const {
    return static_cast<Enum>(class_id());
  }
  bool operator==(const TaskLabel&) const = default;
};

// The labels of one pair, one per pretext task (interact/pretext_tasks.h):
// RG ||p_T - p_j|| at future step 20 (t = 2 s), metres; CD 0: D <= 5,
// 1: <= 10, 2: <= 15, 3: > 15; DM kDmReceding / kDmClosing / kDmSteady; TI
// an Interaction. A label not yet computed holds its task's unset_value.
struct PretextLabels {
  PretextLabels() {
    for (const PretextTaskInfo& task : kPretextTasks) (*this)[task.task].value = task.unset_value;
  }
  TaskLabel& operator[](PretextTask task) { return by_task[static_cast<int>(task)]; }
  const TaskLabel& operator[](PretextTask task) const { return by_task[static_cast<int>(task)]; }
  bool operator==(const PretextLabels&) const = default;

  std::array<TaskLabel, kNumPretextTasks> by_task;
  double cd_distance = 0.0;  // D = min over common steps of ||p_T^t - p_j^t||
  double dm_change = 0.0;    // Dir = D(last common) - D(first common)
};

// RG (masked if either lacks the step), CD (masked with no common step) and
// DM (masked with < 2 common steps). Leaves the TI fields untouched.
void ComputeDistanceLabels(const FutureTrajectory& target, const FutureTrajectory& other,
                           const LabelOptions& options, PretextLabels* labels);

// Where j is relative to T's lane (SPEC §4).
struct LaneRelation {
  bool same_lane = false;        // j's step-19 lane is in T's step-19 corridor
  bool right_neighbour = false;  // ... in the corridor of a right neighbour of T's corridor
  bool left_neighbour = false;
};

// Map-free (or unmatched-lane) relation: j's raw step-19 position in the
// target frame and the heading difference h (degrees, std::nullopt if
// either agent is static: then the h test passes).
LaneRelation GeometricLaneRelation(const Eigen::Vector2d& other_in_frame,
                                   std::optional<double> heading_difference_deg,
                                   const LabelOptions& options);

// TI of an interacting pair. `approach` = FindClosestApproach(target, other)
// (d_I and its steps); `frame` gives x_hat for the t1 == t2 tie rule.
Interaction TypeOfInteraction(Intent intent, const LaneRelation& relation,
                              const ClosestApproach& approach, const FutureTrajectory& target,
                              const FutureTrajectory& other, const io::TargetFrame& frame,
                              const LabelOptions& options);

}  // namespace ssli::interact
