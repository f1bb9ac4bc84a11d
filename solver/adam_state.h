// Everything the Adam loop carries from one iteration to the next, beyond
// the parameters: moments, counters, the shuffle RNG and the current
// epoch's sample order. Saving it with the parameters (checkpoint.h) and
// handing it back to SolveAdam() continues a run exactly as if it had never
// stopped (bit for bit, given a deterministic objective).
//
//   AdamState state;                                    // fresh: a new run
//   SolveAdam(options, &objective, params, &state, &summary);
//   ... WriteCheckpoint(...state...) ... ReadCheckpoint(...) ...
//   SolveAdam(options, &objective, params, &state, &summary);   // resumes
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace ssli::solver {

struct AdamState {
  // False: SolveAdam() starts a run (zero moments, RNG from options.seed).
  bool initialized = false;
  std::vector<float> first_moment;   // m, NumParameters() values
  std::vector<float> second_moment;  // v, NumParameters() values
  int64_t iteration = 0;             // iterations done (accepted + rejected)
  int64_t adam_step = 0;             // accepted updates (Adam's t)
  int epoch = 0;                     // the current epoch, 0-based
  int64_t batch_in_epoch = 0;        // the next batch of the current epoch
  // The current epoch's sample order; empty between epochs (the next one is
  // drawn from `rng` when the epoch starts).
  std::vector<int64_t> order;
  std::array<uint64_t, 4> rng = {0, 0, 0, 0};  // ShuffleRng state
  int consecutive_nonfinite = 0;               // rejected steps in a row
  int64_t total_nonfinite = 0;                 // rejected steps over the run
  // Sums over the accepted iterations of the current epoch, for epoch means.
  double epoch_loss_sum = 0;
  int64_t epoch_accepted = 0;
};

}  // namespace ssli::solver
