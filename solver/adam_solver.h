// The Adam training loop: epochs of shuffled batches of a TrainingObjective,
// one Adam update per batch, with a step learning-rate decay, rejection of
// non-finite steps, per-iteration records and callbacks (Ceres-shaped:
// options, a summary, IterationCallbacks).
//
// Each epoch visits every sample once, in an order drawn from the state's
// RNG (options.shuffle) and cut into batches of options.batch_size. A step
// whose evaluation fails or whose loss or gradient has a non-finite value
// is rejected: parameters and moments stay as they were, the batch counts
// as consumed, the record says accepted = false, and after
// options.max_consecutive_nonfinite rejections in a row the run ends with
// TerminationType::kFailure and the reason. Parameters never become NaN.
//
// The loop's whole state is in `state` (adam_state.h): pass a fresh state to
// start a run, or a state restored from a checkpoint to continue one, which
// reproduces the uninterrupted run bit for bit if the objective is
// deterministic. The epoch and iteration limits count over resumes.
//
//   AdamOptions options;  options.max_epochs = 36;
//   AdamState state;
//   TrainingSummary summary;
//   SolveAdam(options, &objective, params.data(), &state, &summary);
//   LOG(INFO) << summary.BriefReport();
#pragma once

#include "solver/adam_options.h"
#include "solver/adam_state.h"
#include "solver/iteration_callback.h"
#include "solver/training_objective.h"
#include "solver/training_summary.h"

namespace ssli::solver {

// parameters: objective->NumParameters() values, updated in place. Invalid
// options, a state of another size, or an empty epoch end the call with
// kFailure before any evaluation (summary->message says why).
void SolveAdam(const AdamOptions& options, TrainingObjective* objective, float* parameters,
               AdamState* state, TrainingSummary* summary);

// The learning rate of the iteration with 0-based index `iteration` in
// (0-based) `epoch`.
double AdamLearningRate(const AdamOptions& options, int64_t iteration, int epoch);

// Batches per epoch for num_samples samples (0 if drop_last_batch leaves none).
int64_t BatchesPerEpoch(const AdamOptions& options, int64_t num_samples);

}  // namespace ssli::solver
