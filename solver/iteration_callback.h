// Called by the solvers after every iteration (Ceres' IterationCallback):
// sees the iteration's record, the updated parameters and the solver state,
// and decides whether the run goes on. Checkpointing, logging, validation
// and progress lines are callbacks.
//
//   class StopWhenSmall : public IterationCallback {
//    public:
//     CallbackReturnType operator()(const IterationContext& c) override {
//       return c.record.loss < 1e-3 ? CallbackReturnType::kTerminate
//                                   : CallbackReturnType::kContinue;
//     }
//   };
//   options.callbacks.push_back(&stop);
#pragma once

#include <cstdint>
#include <string>

#include "solver/iteration_record.h"

namespace ssli::solver {

struct AdamState;
struct TrainingSummary;

enum class CallbackReturnType {
  kContinue,   // go on
  kTerminate,  // stop, the run succeeded (TerminationType::kUserSuccess)
  kAbort,      // stop, the run failed (TerminationType::kUserFailure)
};

// Valid only during the call.
struct IterationContext {
  const IterationRecord& record;
  const TrainingSummary& summary;  // names, options, records so far
  const float* parameters;         // after this iteration's update
  int64_t num_parameters;
  const AdamState* state;  // Adam's state after this iteration; null for LBFGS
  // When returning kTerminate or kAbort, the callback may say why here; it
  // becomes the summary's message.
  std::string* message;
};

class IterationCallback {
 public:
  virtual ~IterationCallback() = default;
  virtual CallbackReturnType operator()(const IterationContext& context) = 0;
};

}  // namespace ssli::solver
