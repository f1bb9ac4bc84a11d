#include "solver/adam_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include <glog/logging.h>

#include "solver/adam_update.h"
#include "solver/gradient_norms.h"
#include "solver/shuffle_rng.h"

namespace ssli::solver {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

void Finish(TerminationType type, std::string message, Clock::time_point start,
            TrainingSummary* summary) {
  summary->termination_type = type;
  summary->message = std::move(message);
  summary->total_time_in_seconds = SecondsSince(start);
}

// False with a message if `state` cannot continue on this objective.
bool CheckState(const AdamState& state, int64_t num_parameters, int64_t num_samples,
                int64_t batches_per_epoch, std::string* error) {
  if (static_cast<int64_t>(state.first_moment.size()) != num_parameters ||
      static_cast<int64_t>(state.second_moment.size()) != num_parameters) {
    *error = "Adam state has " + std::to_string(state.first_moment.size()) + " / " +
             std::to_string(state.second_moment.size()) + " moments for an objective with " +
             std::to_string(num_parameters) + " parameters";
    return false;
  }
  if (!state.order.empty() && static_cast<int64_t>(state.order.size()) != num_samples) {
    *error = "Adam state's epoch order has " + std::to_string(state.order.size()) +
             " samples, the objective " + std::to_string(num_samples);
    return false;
  }
  for (int64_t s : state.order) {
    if (s < 0 || s >= num_samples) {
      *error = "Adam state's epoch order holds sample " + std::to_string(s) + " of " +
               std::to_string(num_samples);
      return false;
    }
  }
  if (state.batch_in_epoch < 0 || state.batch_in_epoch >= std::max<int64_t>(1, batches_per_epoch) ||
      (state.batch_in_epoch > 0 && state.order.empty())) {
    *error = "Adam state's batch " + std::to_string(state.batch_in_epoch) +
             " is outside an epoch of " + std::to_string(batches_per_epoch) + " batches";
    return false;
  }
  return true;
}

}  // namespace

double AdamLearningRate(const AdamOptions& o, int64_t iteration, int epoch) {
  const bool decayed = (o.decay_at_iteration >= 0 && iteration >= o.decay_at_iteration) ||
                       (o.decay_at_epoch >= 0 && epoch >= o.decay_at_epoch);
  return decayed ? o.decayed_learning_rate : o.learning_rate;
}

int64_t BatchesPerEpoch(const AdamOptions& o, int64_t num_samples) {
  return o.drop_last_batch ? num_samples / o.batch_size
                           : (num_samples + o.batch_size - 1) / o.batch_size;
}

void SolveAdam(const AdamOptions& options, TrainingObjective* objective, float* parameters,
               AdamState* state, TrainingSummary* summary) {
  CHECK(objective != nullptr && parameters != nullptr && state != nullptr && summary != nullptr);
  const Clock::time_point start = Clock::now();
  *summary = TrainingSummary();
  summary->solver = "adam";
  summary->options_json = AdamOptionsToJson(options);

  std::string error;
  if (!options.IsValid(&error)) return Finish(TerminationType::kFailure, error, start, summary);

  const int64_t num_parameters = objective->NumParameters();
  const int64_t num_samples = objective->NumSamples();
  const std::vector<ParameterBlockRange> blocks = objective->ParameterBlocks();
  CheckParameterBlocks(blocks, num_parameters);
  summary->num_parameters = num_parameters;
  summary->num_samples = num_samples;
  summary->term_names = objective->TermNames();
  for (const ParameterBlockRange& b : blocks) {
    summary->block_names.push_back(b.name);
    summary->block_sizes.push_back(b.size);
  }
  const int64_t batches_per_epoch = BatchesPerEpoch(options, num_samples);
  summary->batches_per_epoch = batches_per_epoch;
  if (batches_per_epoch == 0) {
    return Finish(TerminationType::kFailure,
                  "empty training set: " + std::to_string(num_samples) + " samples give no batch" +
                      (options.drop_last_batch
                           ? " of " + std::to_string(options.batch_size) + " (drop_last_batch)"
                           : ""),
                  start, summary);
  }

  if (!state->initialized) {
    *state = AdamState();
    state->initialized = true;
    state->first_moment.assign(num_parameters, 0.0f);
    state->second_moment.assign(num_parameters, 0.0f);
    state->rng = ShuffleRng(options.seed).state();
  } else if (!CheckState(*state, num_parameters, num_samples, batches_per_epoch, &error)) {
    return Finish(TerminationType::kFailure, error, start, summary);
  }
  summary->first_iteration = state->iteration;

  const AdamStepConstants constants_template{options.learning_rate, options.beta1, options.beta2,
                                             options.epsilon};
  std::vector<float> gradient(num_parameters);
  while (true) {
    if (state->epoch >= options.max_epochs) {
      return Finish(TerminationType::kCompleted,
                    "completed " + std::to_string(options.max_epochs) + " epochs (" +
                        std::to_string(state->iteration) + " iterations)",
                    start, summary);
    }
    if (options.max_iterations >= 0 && state->iteration >= options.max_iterations) {
      return Finish(TerminationType::kCompleted,
                    "reached max_iterations = " + std::to_string(options.max_iterations) +
                        " (epoch " + std::to_string(state->epoch) + ")",
                    start, summary);
    }
    const Clock::time_point iteration_start = Clock::now();
    if (state->order.empty()) {  // a new epoch
      ShuffleRng rng(state->rng);
      if (options.shuffle) {
        state->order = rng.Permutation(num_samples);
      } else {
        state->order.resize(num_samples);
        for (int64_t i = 0; i < num_samples; ++i) state->order[i] = i;
      }
      state->rng = rng.state();
      state->batch_in_epoch = 0;
      state->epoch_loss_sum = 0;
      state->epoch_accepted = 0;
    }
    const int64_t first = state->batch_in_epoch * options.batch_size;
    const int64_t size = std::min<int64_t>(options.batch_size, num_samples - first);
    const std::span<const int64_t> batch(state->order.data() + first, size);

    IterationRecord record;
    record.iteration = state->iteration + 1;
    record.epoch = state->epoch;
    record.batch_in_epoch = state->batch_in_epoch;
    record.batch_size = static_cast<int>(size);
    record.learning_rate = AdamLearningRate(options, state->iteration, state->epoch);

    ObjectiveEvaluation evaluation;
    const bool evaluated = objective->Evaluate(batch, parameters, &evaluation, gradient.data());
    CHECK(!evaluated || evaluation.terms.size() == summary->term_names.size())
        << "Evaluate returned " << evaluation.terms.size() << " terms for "
        << summary->term_names.size() << " names";
    record.loss = evaluated ? evaluation.total : std::nan("");
    record.terms = std::move(evaluation.terms);
    record.extra_gradient_norms = std::move(evaluation.extra_gradient_norms);
    record.times = evaluation.times;
    bool finite = false;
    if (evaluated) {
      const double squared = SquaredNormAndBlockNorms(gradient.data(), num_parameters, blocks,
                                                      &record.block_gradient_norms);
      record.gradient_norm = std::sqrt(squared);
      finite = std::isfinite(evaluation.total) && std::isfinite(squared);
    } else {
      record.gradient_norm = std::nan("");
      record.block_gradient_norms.assign(blocks.size(), std::nan(""));
    }

    if (finite) {
      const Clock::time_point update_start = Clock::now();
      AdamStepConstants constants = constants_template;
      constants.learning_rate = record.learning_rate;
      ++state->adam_step;
      AdamUpdate(constants, state->adam_step, num_parameters, gradient.data(),
                 state->first_moment.data(), state->second_moment.data(), parameters);
      record.times.update = SecondsSince(update_start);
      record.accepted = true;
      state->consecutive_nonfinite = 0;
      state->epoch_loss_sum += record.loss;
      ++state->epoch_accepted;
      ++summary->num_accepted;
    } else {
      ++state->consecutive_nonfinite;
      ++state->total_nonfinite;
      ++summary->num_rejected;
      LOG(WARNING) << "iteration " << record.iteration << ": "
                   << (evaluated ? "non-finite loss or gradient" : "evaluation failed") << " (loss "
                   << record.loss << "), step rejected (" << state->consecutive_nonfinite
                   << " in a row)";
    }
    record.adam_step = state->adam_step;

    ++state->iteration;
    ++state->batch_in_epoch;
    if (state->batch_in_epoch == batches_per_epoch) {
      record.end_of_epoch = true;
      ++state->epoch;
      state->batch_in_epoch = 0;
      state->order.clear();
    }
    record.iteration_seconds = SecondsSince(iteration_start);
    summary->total_times += record.times;
    summary->records.push_back(std::move(record));

    const IterationRecord& done = summary->records.back();
    for (IterationCallback* callback : options.callbacks) {
      std::string message;
      const IterationContext context{done, *summary, parameters, num_parameters, state, &message};
      const CallbackReturnType action = (*callback)(context);
      if (action == CallbackReturnType::kTerminate) {
        return Finish(TerminationType::kUserSuccess,
                      message.empty() ? "a callback ended the run at iteration " +
                                            std::to_string(done.iteration)
                                      : message,
                      start, summary);
      }
      if (action == CallbackReturnType::kAbort) {
        return Finish(TerminationType::kUserFailure,
                      message.empty() ? "a callback aborted the run at iteration " +
                                            std::to_string(done.iteration)
                                      : message,
                      start, summary);
      }
    }
    if (state->consecutive_nonfinite >= options.max_consecutive_nonfinite) {
      return Finish(TerminationType::kFailure,
                    std::to_string(state->consecutive_nonfinite) +
                        " consecutive non-finite evaluations (max_consecutive_nonfinite = " +
                        std::to_string(options.max_consecutive_nonfinite) +
                        "), the last at iteration " + std::to_string(done.iteration) + " (loss " +
                        std::to_string(done.loss) +
                        "); parameters are those of the last accepted step",
                    start, summary);
    }
  }
}

}  // namespace ssli::solver
