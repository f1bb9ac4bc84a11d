// The result of a training run (Ceres' Solver::Summary): why it stopped,
// what it did iteration by iteration, and where the time went.
//
//   TrainingSummary summary;
//   SolveAdam(options, &objective, params, &state, &summary);
//   std::cout << summary.BriefReport() << "\n";
//   WriteSolverReport(run_dir + "/solver_report.txt", summary, nullptr, &error);
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "solver/iteration_record.h"
#include "solver/training_objective.h"

namespace ssli::solver {

enum class TerminationType {
  kNotRun,       // the solver has not (successfully) started
  kCompleted,    // reached max_epochs or max_iterations
  kUserSuccess,  // a callback returned kTerminate
  kUserFailure,  // a callback returned kAbort
  kFailure,      // invalid options or state, an empty training set, or
                 // max_consecutive_nonfinite rejected steps in a row
};
// "NOT_RUN", "COMPLETED", "USER_SUCCESS", "USER_FAILURE", "FAILURE".
const char* TerminationTypeName(TerminationType type);

struct TrainingSummary {
  // One line: termination, iterations, loss first -> last, time.
  std::string BriefReport() const;
  // Options, problem size, per-epoch means of every term, a table of
  // iterations (a spread-out sample plus every rejected step), final
  // gradient norms per block, the time split and the termination reason.
  std::string FullReport() const;
  // True for kCompleted and kUserSuccess.
  bool IsSolutionUsable() const;

  TerminationType termination_type = TerminationType::kNotRun;
  std::string message;  // why the run stopped, in words

  std::string solver = "adam";
  std::string options_json;  // AdamOptionsToJson of the run's options
  int64_t num_parameters = 0;
  int64_t num_samples = 0;
  int64_t batches_per_epoch = 0;
  std::vector<std::string> term_names;   // of IterationRecord::terms
  std::vector<std::string> block_names;  // of IterationRecord::block_gradient_norms
  std::vector<int64_t> block_sizes;

  int64_t first_iteration = 0;           // iterations done before this call (resume point)
  std::vector<IterationRecord> records;  // this call's iterations, in order
  int64_t num_accepted = 0;
  int64_t num_rejected = 0;

  PhaseTimes total_times;            // summed over records
  double total_time_in_seconds = 0;  // wall time of the call
};

}  // namespace ssli::solver
