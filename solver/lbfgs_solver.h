// A full-batch LBFGS variant of training through Ceres (e.g. to fine-tune
// on a fixed large batch): the TrainingObjective on one fixed sample set
// becomes a ceres::FirstOrderFunction over the flat parameters (double on
// the Ceres side, converted to and from float for the objective) and is
// minimised by ceres::GradientProblemSolver with an LBFGS line search.
//
// Ceres rejects trial points whose evaluation fails, so a non-finite loss
// or gradient (Evaluate returns false) only shortens the line search; the
// parameters handed back are Ceres' final accepted point.
//
//   LbfgsOptions options;
//   options.ceres.max_num_iterations = 100;
//   LbfgsSummary summary;
//   SolveLbfgs(options, &objective, samples, params.data(), &summary);
//   std::cout << summary.FullReport();   // ours, then Ceres' FullReport
#pragma once

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include <ceres/gradient_problem_solver.h>

#include "solver/iteration_callback.h"
#include "solver/training_objective.h"
#include "solver/training_summary.h"

namespace ssli::solver {

struct LbfgsOptions {
  LbfgsOptions();
  // Ceres' own check, plus: a line-search direction of LBFGS or BFGS.
  bool IsValid(std::string* error) const;

  // Passed to ceres::Solve. Defaults are Ceres' (LBFGS, Wolfe line search,
  // 50 iterations) except function_tolerance = 1e-9, since a training loss
  // in float rarely improves by Ceres' default relative 1e-6 per step near
  // the end yet still makes progress.
  ceres::GradientProblemSolver::Options ceres;
  // Called after every Ceres iteration (iteration 0 is the starting point)
  // with IterationContext::state = null; not owned.
  std::vector<IterationCallback*> callbacks;
};

struct LbfgsSummary {
  // One line per solver.
  std::string BriefReport() const;
  // training.FullReport() followed by Ceres' FullReport().
  std::string FullReport() const;

  // records: one per Ceres iteration (epoch 0, learning_rate = Ceres' step
  // size, accepted = step_is_successful, terms and block norms of the
  // evaluation at the iteration's point; times.data / forward / backward
  // summed over the iteration's evaluations, times.update = the rest of the
  // iteration: Ceres' direction and line-search work).
  TrainingSummary training;
  ceres::GradientProblemSolver::Summary ceres;
};

// parameters: objective->NumParameters() values, updated in place with the
// final point. samples: the fixed batch (non-empty, indices in range).
void SolveLbfgs(const LbfgsOptions& options, TrainingObjective* objective,
                std::span<const int64_t> samples, float* parameters, LbfgsSummary* summary);

}  // namespace ssli::solver
