#include "solver/lbfgs_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>

#include <ceres/first_order_function.h>
#include <ceres/gradient_problem.h>
#include <ceres/iteration_callback.h>
#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include "solver/gradient_norms.h"

namespace ssli::solver {
namespace {

using Clock = std::chrono::steady_clock;

// What one evaluation produced, kept so the iteration callback can attach
// the terms of the point Ceres accepted.
struct EvaluationLog {
  double total = 0;
  std::vector<double> terms;
  std::vector<double> block_norms;
  std::vector<NamedValue> extra_norms;
  PhaseTimes times;
};

class ObjectiveFunction final : public ceres::FirstOrderFunction {
 public:
  ObjectiveFunction(TrainingObjective* objective, std::span<const int64_t> samples,
                    std::vector<ParameterBlockRange> blocks)
      : objective_(objective),
        samples_(samples.begin(), samples.end()),
        blocks_(std::move(blocks)),
        parameters_(objective->NumParameters()),
        gradient_(objective->NumParameters()) {}

  bool Evaluate(const double* parameters, double* cost, double* gradient) const override {
    const int64_t n = objective_->NumParameters();
    for (int64_t i = 0; i < n; ++i) parameters_[i] = static_cast<float>(parameters[i]);
    ObjectiveEvaluation evaluation;
    const bool ok = objective_->Evaluate(samples_, parameters_.data(), &evaluation,
                                         gradient ? gradient_.data() : nullptr);
    if (!ok || !std::isfinite(evaluation.total)) return false;
    EvaluationLog log{evaluation.total,
                      std::move(evaluation.terms),
                      {},
                      std::move(evaluation.extra_gradient_norms),
                      evaluation.times};
    if (gradient != nullptr) {
      for (int64_t i = 0; i < n; ++i) {
        if (!std::isfinite(gradient_[i])) return false;
        gradient[i] = gradient_[i];
      }
      for (const ParameterBlockRange& b : blocks_) {
        log.block_norms.push_back(GradientNorm(gradient_.data(), b.offset, b.size));
      }
    }
    *cost = evaluation.total;
    pending_.push_back(std::move(log));
    return true;
  }

  int NumParameters() const override { return static_cast<int>(objective_->NumParameters()); }

  // The evaluations since the last call, emptied.
  std::vector<EvaluationLog> TakePending() const { return std::exchange(pending_, {}); }

 private:
  TrainingObjective* objective_;
  std::vector<int64_t> samples_;
  std::vector<ParameterBlockRange> blocks_;
  // Ceres' FirstOrderFunction::Evaluate is const; these are scratch and log.
  mutable std::vector<float> parameters_;
  mutable std::vector<float> gradient_;
  mutable std::vector<EvaluationLog> pending_;
};

// Turns each Ceres iteration into an IterationRecord and runs the ssli
// callbacks on it.
class RecordingCallback final : public ceres::IterationCallback {
 public:
  RecordingCallback(const ObjectiveFunction* function, const LbfgsOptions* options,
                    const double* parameters, int64_t num_samples, TrainingSummary* summary)
      : function_(function),
        options_(options),
        parameters_(parameters),
        num_samples_(num_samples),
        summary_(summary),
        floats_(summary->num_parameters) {}

  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    IterationRecord r;
    r.iteration = s.iteration;
    r.batch_size = static_cast<int>(num_samples_);
    r.accepted = s.step_is_successful || s.iteration == 0;
    r.adam_step = s.iteration;
    r.loss = s.cost;
    r.gradient_norm = s.gradient_norm;
    r.learning_rate = s.step_size;
    r.iteration_seconds = s.iteration_time_in_seconds;
    std::vector<EvaluationLog> logs = function_->TakePending();
    for (const EvaluationLog& log : logs) r.times += log.times;
    r.terms.assign(summary_->term_names.size(), std::nan(""));
    r.block_gradient_norms.assign(summary_->block_names.size(), std::nan(""));
    // The evaluation at the iteration's point is the latest with its cost.
    for (auto it = logs.rbegin(); it != logs.rend(); ++it) {
      if (it->total == s.cost) {
        r.terms = it->terms;
        if (!it->block_norms.empty()) r.block_gradient_norms = it->block_norms;
        r.extra_gradient_norms = it->extra_norms;
        break;
      }
    }
    r.times.update = std::max(0.0, s.iteration_time_in_seconds - r.times.total());
    if (r.accepted) {
      ++summary_->num_accepted;
    } else {
      ++summary_->num_rejected;
    }
    summary_->total_times += r.times;
    summary_->records.push_back(std::move(r));

    const IterationRecord& done = summary_->records.back();
    if (options_->callbacks.empty()) return ceres::SOLVER_CONTINUE;
    for (int64_t i = 0; i < summary_->num_parameters; ++i) {
      floats_[i] = static_cast<float>(parameters_[i]);
    }
    for (solver::IterationCallback* callback : options_->callbacks) {
      const IterationContext context{done,    *summary_, floats_.data(), summary_->num_parameters,
                                     nullptr, &message_};
      const CallbackReturnType action = (*callback)(context);
      if (action == CallbackReturnType::kTerminate) return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
      if (action == CallbackReturnType::kAbort) return ceres::SOLVER_ABORT;
    }
    return ceres::SOLVER_CONTINUE;
  }

  const std::string& message() const { return message_; }

 private:
  const ObjectiveFunction* function_;
  const LbfgsOptions* options_;
  const double* parameters_;
  int64_t num_samples_;
  TrainingSummary* summary_;
  std::vector<float> floats_;
  std::string message_;
};

TerminationType FromCeres(ceres::TerminationType type) {
  switch (type) {
    case ceres::CONVERGENCE:
    case ceres::NO_CONVERGENCE:
      return TerminationType::kCompleted;
    case ceres::USER_SUCCESS:
      return TerminationType::kUserSuccess;
    case ceres::USER_FAILURE:
      return TerminationType::kUserFailure;
    case ceres::FAILURE:
      return TerminationType::kFailure;
  }
  return TerminationType::kFailure;
}

}  // namespace

LbfgsOptions::LbfgsOptions() { ceres.function_tolerance = 1e-9; }

bool LbfgsOptions::IsValid(std::string* error) const {
  if (!ceres.IsValid(error)) {
    *error = "LbfgsOptions.ceres: " + *error;
    return false;
  }
  if (ceres.line_search_direction_type != ceres::LBFGS &&
      ceres.line_search_direction_type != ceres::BFGS) {
    *error = std::string("LbfgsOptions.ceres.line_search_direction_type = ") +
             ceres::LineSearchDirectionTypeToString(ceres.line_search_direction_type) +
             ": must be LBFGS or BFGS";
    return false;
  }
  for (size_t i = 0; i < callbacks.size(); ++i) {
    if (callbacks[i] == nullptr) {
      *error = "LbfgsOptions.callbacks = " + std::to_string(i) + ": entry is null";
      return false;
    }
  }
  return true;
}

std::string LbfgsSummary::BriefReport() const {
  return training.BriefReport() + "\n" + ceres.BriefReport();
}

std::string LbfgsSummary::FullReport() const {
  return training.FullReport() + "\nCeres GradientProblemSolver report\n" + ceres.FullReport() +
         "\n";
}

void SolveLbfgs(const LbfgsOptions& options, TrainingObjective* objective,
                std::span<const int64_t> samples, float* parameters, LbfgsSummary* summary) {
  CHECK(objective != nullptr && parameters != nullptr && summary != nullptr);
  const Clock::time_point start = Clock::now();
  *summary = LbfgsSummary();
  TrainingSummary& t = summary->training;
  t.solver = "lbfgs";
  auto finish = [&](TerminationType type, std::string message) {
    t.termination_type = type;
    t.message = std::move(message);
    t.total_time_in_seconds = std::chrono::duration<double>(Clock::now() - start).count();
  };

  const int64_t n = objective->NumParameters();
  const std::vector<ParameterBlockRange> blocks = objective->ParameterBlocks();
  CheckParameterBlocks(blocks, n);
  t.num_parameters = n;
  t.num_samples = static_cast<int64_t>(samples.size());
  t.batches_per_epoch = 1;
  t.term_names = objective->TermNames();
  for (const ParameterBlockRange& b : blocks) {
    t.block_names.push_back(b.name);
    t.block_sizes.push_back(b.size);
  }
  const auto& c = options.ceres;
  nlohmann::ordered_json j;
  j["line_search_direction_type"] =
      ceres::LineSearchDirectionTypeToString(c.line_search_direction_type);
  j["line_search_type"] = ceres::LineSearchTypeToString(c.line_search_type);
  j["max_lbfgs_rank"] = c.max_lbfgs_rank;
  j["max_num_iterations"] = c.max_num_iterations;
  j["function_tolerance"] = c.function_tolerance;
  j["gradient_tolerance"] = c.gradient_tolerance;
  j["parameter_tolerance"] = c.parameter_tolerance;
  j["batch_samples"] = t.num_samples;
  t.options_json = j.dump();

  std::string error;
  if (!options.IsValid(&error)) return finish(TerminationType::kFailure, error);
  if (samples.empty()) return finish(TerminationType::kFailure, "empty batch: no samples");
  for (int64_t s : samples) {
    if (s < 0 || s >= objective->NumSamples()) {
      return finish(TerminationType::kFailure, "sample " + std::to_string(s) + " outside [0, " +
                                                   std::to_string(objective->NumSamples()) + ")");
    }
  }
  CHECK_LE(n, int64_t{std::numeric_limits<int>::max()}) << "Ceres counts parameters in int";

  std::vector<double> x(parameters, parameters + n);
  auto* function = new ObjectiveFunction(objective, samples, blocks);
  ceres::GradientProblem problem(function);  // owns `function`
  RecordingCallback recorder(function, &options, x.data(), t.num_samples, &t);
  ceres::GradientProblemSolver::Options ceres_options = options.ceres;
  ceres_options.callbacks.push_back(&recorder);
  ceres_options.update_state_every_iteration = true;  // callbacks see the current point
  ceres::Solve(ceres_options, problem, x.data(), &summary->ceres);

  bool finite = true;
  for (double v : x) finite = finite && std::isfinite(v);
  if (finite) {
    for (int64_t i = 0; i < n; ++i) parameters[i] = static_cast<float>(x[i]);
  }
  std::string message = summary->ceres.message;
  if (!recorder.message().empty()) message = recorder.message() + " (" + message + ")";
  finish(FromCeres(summary->ceres.termination_type),
         std::string(ceres::TerminationTypeToString(summary->ceres.termination_type)) + ": " +
             message);
}

}  // namespace ssli::solver
