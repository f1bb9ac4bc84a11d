#include "solver/root_callbacks.h"

#include <string>

namespace ssli::solver {

CallbackReturnType RootCallbacks::operator()(const IterationContext& context) {
  CallbackReturnType action = CallbackReturnType::kContinue;
  std::string message;
  if (ranks_->is_root()) {
    for (IterationCallback* callback : callbacks_) {
      const IterationContext mine{context.record,         context.summary, context.parameters,
                                  context.num_parameters, context.state,   &message};
      action = (*callback)(mine);
      if (action != CallbackReturnType::kContinue) break;
    }
  }
  if (ranks_->size() > 1) {
    // One broadcast: the action's code, then its message.
    std::string decision = std::to_string(static_cast<int>(action)) + "\n" + message;
    std::string error;
    if (!ranks_->Broadcast(&decision, &error)) {
      *context.message = error;
      return CallbackReturnType::kAbort;
    }
    const size_t newline = decision.find('\n');
    action = static_cast<CallbackReturnType>(std::stoi(decision.substr(0, newline)));
    message = decision.substr(newline + 1);
  }
  if (action != CallbackReturnType::kContinue) *context.message = message;
  return action;
}

}  // namespace ssli::solver
