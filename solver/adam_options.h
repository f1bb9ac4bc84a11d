// Options of the Adam training loop (adam_solver.h). Defaults are the
// paper's (§V-C "Training"): Adam, learning rate 1e-3 decayed to 1e-4,
// batch 32, betas 0.9 / 0.999, epsilon 1e-8 (PyTorch's Adam defaults).
//
//   AdamOptions options;
//   options.max_epochs = 36;
//   options.decay_at_epoch = 32;        // LaneGCN; the paper decays at 93k steps
//   std::string error;
//   if (!options.IsValid(&error)) LOG(ERROR) << error;
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace ssli::solver {

class IterationCallback;

struct AdamOptions {
  // Returns false with a message naming the first invalid field.
  bool IsValid(std::string* error) const;

  // Step size before the decay point.
  double learning_rate = 1e-3;
  // Step size from the decay point on (a single step decay, as in the paper).
  double decayed_learning_rate = 1e-4;
  // Iterations (batches, 0-based) with index >= this use decayed_learning_rate;
  // -1: no decay by iteration. The paper decays at 93k steps.
  int64_t decay_at_iteration = -1;
  // Epochs (0-based) with index >= this use decayed_learning_rate; -1: no
  // decay by epoch. Whichever of the two decay points comes first applies.
  int decay_at_epoch = -1;
  // Exponential decay rates of the first and second moment estimates.
  double beta1 = 0.9;
  double beta2 = 0.999;
  // Added to sqrt(second moment) in the update's denominator.
  double epsilon = 1e-8;

  // Samples per batch; the last batch of an epoch may be smaller unless
  // drop_last_batch.
  int batch_size = 32;
  // Drop an epoch's final partial batch (PyTorch's drop_last).
  bool drop_last_batch = false;
  // Visit the samples in a new random order every epoch (else in index order).
  bool shuffle = true;
  // Seed of the shuffle RNG, used when a run starts from a fresh state.
  uint64_t seed = 1;

  // The run ends after this many epochs (counted over resumes).
  int max_epochs = 1;
  // ... or after this many iterations in total (over resumes); -1: no limit.
  int64_t max_iterations = -1;
  // A step whose loss or gradient is not finite is rejected (parameters and
  // moments unchanged); this many rejections in a row end the run.
  int max_consecutive_nonfinite = 5;

  // Called after every iteration, in order; not owned. Any of them can end
  // the run (IterationCallback).
  std::vector<IterationCallback*> callbacks;
};

// The options as a JSON object string (callbacks omitted), for checkpoints
// and reports.
std::string AdamOptionsToJson(const AdamOptions& options);
// Parses AdamOptionsToJson's output over `options` (fields absent from the
// JSON keep their value); false with a message on malformed input.
bool AdamOptionsFromJson(const std::string& json, AdamOptions* options, std::string* error);

}  // namespace ssli::solver
