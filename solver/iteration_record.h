// What happened in one training iteration (one batch): the loss and its
// terms, the gradient norms per parameter block, the learning rate and the
// time per phase. The solvers keep one record per iteration in their
// summary, hand it to the IterationCallbacks and the train_log.jsonl writer.
// Term and block names live once in the summary (TrainingSummary::term_names,
// block_names), in the order of the vectors here.
#pragma once

#include <cstdint>
#include <vector>

#include "solver/training_objective.h"

namespace ssli::solver {

struct IterationRecord {
  int64_t iteration = 0;       // 1-based, over resumes: the run's step number
  int epoch = 0;               // 0-based epoch the batch belongs to
  int64_t batch_in_epoch = 0;  // 0-based batch index within the epoch
  int batch_size = 0;          // samples in this batch
  bool end_of_epoch = false;   // the epoch's last batch
  // False: the loss or gradient was not finite (or Evaluate failed) and the
  // step was rejected; parameters and moments are unchanged.
  bool accepted = false;
  int64_t adam_step = 0;  // accepted steps so far (Adam's t), after this one

  double loss = 0;                               // the total; may be non-finite if rejected
  std::vector<double> terms;                     // per TermNames()
  double gradient_norm = 0;                      // of the whole gradient
  std::vector<double> block_gradient_norms;      // per ParameterBlocks()
  std::vector<NamedValue> extra_gradient_norms;  // from the objective
  double learning_rate = 0;                      // used for this step
  PhaseTimes times;
  double iteration_seconds = 0;  // wall time of the whole iteration
};

}  // namespace ssli::solver
