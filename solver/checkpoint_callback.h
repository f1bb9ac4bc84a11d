// An IterationCallback that keeps a run's checkpoints in a directory:
// `last.ckpt` at every epoch end (and every `every_n_iterations` if set),
// `best.ckpt` whenever an epoch-end score improves (lower is better; by
// default the epoch's mean training loss, or e.g. validation minFDE from a
// scorer). Writes are atomic; a failed write aborts the run with the reason.
//
//   CheckpointCallbackOptions o{.directory = run_dir, .architecture = fingerprint,
//                               .options_json = AdamOptionsToJson(options)};
//   CheckpointCallback checkpoints(o);
//   checkpoints.set_best_score(resumed.best_score);   // when resuming
//   options.callbacks.push_back(&checkpoints);
#pragma once

#include <cstdint>
#include <functional>
#include <limits>
#include <string>

#include "solver/iteration_callback.h"

namespace ssli::solver {

struct CheckpointCallbackOptions {
  bool IsValid(std::string* error) const;

  std::string directory;     // existing directory for last.ckpt and best.ckpt
  std::string architecture;  // Checkpoint::architecture
  std::string options_json;  // Checkpoint::options_json
  // Also write last.ckpt after every this many iterations; 0: epoch ends only.
  int64_t every_n_iterations = 0;
};

// Lower is better; false with a message aborts the run.
using CheckpointScorer =
    std::function<bool(const IterationContext& context, double* score, std::string* error)>;

class CheckpointCallback final : public IterationCallback {
 public:
  // CHECKs options.IsValid(). A null scorer scores an epoch by its mean
  // training loss over accepted iterations.
  explicit CheckpointCallback(CheckpointCallbackOptions options, CheckpointScorer scorer = {});

  CallbackReturnType operator()(const IterationContext& context) override;

  // The best score so far (+inf initially); restore it when resuming.
  double best_score() const { return best_score_; }
  void set_best_score(double score) { best_score_ = score; }

  static std::string LastPath(const std::string& directory) { return directory + "/last.ckpt"; }
  static std::string BestPath(const std::string& directory) { return directory + "/best.ckpt"; }

 private:
  CheckpointCallbackOptions options_;
  CheckpointScorer scorer_;
  double best_score_ = std::numeric_limits<double>::infinity();
};

}  // namespace ssli::solver
