#include "solver/checkpoint_callback.h"

#include <cmath>
#include <utility>

#include <glog/logging.h>

#include "solver/adam_state.h"
#include "solver/checkpoint.h"

namespace ssli::solver {

bool CheckpointCallbackOptions::IsValid(std::string* error) const {
  if (directory.empty()) {
    *error = "CheckpointCallbackOptions.directory is empty";
    return false;
  }
  if (every_n_iterations < 0) {
    *error =
        "CheckpointCallbackOptions.every_n_iterations = " + std::to_string(every_n_iterations) +
        ": must be >= 0";
    return false;
  }
  return true;
}

CheckpointCallback::CheckpointCallback(CheckpointCallbackOptions options, CheckpointScorer scorer)
    : options_(std::move(options)), scorer_(std::move(scorer)) {
  std::string error;
  CHECK(options_.IsValid(&error)) << error;
}

CallbackReturnType CheckpointCallback::operator()(const IterationContext& context) {
  const IterationRecord& r = context.record;
  const bool periodic =
      options_.every_n_iterations > 0 && r.iteration % options_.every_n_iterations == 0;
  if (!r.end_of_epoch && !periodic) return CallbackReturnType::kContinue;
  if (context.state == nullptr) {
    *context.message = "CheckpointCallback needs the Adam state (not available in LBFGS)";
    return CallbackReturnType::kAbort;
  }
  bool improved = false;
  if (r.end_of_epoch) {
    double score;
    std::string error;
    if (scorer_) {
      if (!scorer_(context, &score, &error)) {
        *context.message = "checkpoint scorer failed: " + error;
        return CallbackReturnType::kAbort;
      }
    } else {
      const AdamState& s = *context.state;
      score = s.epoch_accepted > 0 ? s.epoch_loss_sum / s.epoch_accepted
                                   : std::numeric_limits<double>::infinity();
    }
    if (std::isfinite(score) && score < best_score_) {
      best_score_ = score;
      improved = true;
    }
  }
  Checkpoint checkpoint{
      options_.architecture, options_.options_json, best_score_,
      std::vector<float>(context.parameters, context.parameters + context.num_parameters),
      *context.state};
  std::string error;
  if (!WriteCheckpoint(LastPath(options_.directory), checkpoint, &error) ||
      (improved && !WriteCheckpoint(BestPath(options_.directory), checkpoint, &error))) {
    *context.message = "cannot write checkpoint: " + error;
    return CallbackReturnType::kAbort;
  }
  return CallbackReturnType::kContinue;
}

}  // namespace ssli::solver
