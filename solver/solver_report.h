// RUN_DIR/solver_report.txt: what a user reads to see what a training run
// did -- the Adam summary's FullReport() and, if an LBFGS phase ran, its
// report with Ceres' FullReport() -- written atomically.
//
//   if (!WriteSolverReport(run_dir + "/solver_report.txt", summary, &lbfgs_or_null, &error)) ...
#pragma once

#include <string>

#include "solver/lbfgs_solver.h"
#include "solver/training_summary.h"

namespace ssli::solver {

// The report text: adam (may be null) then lbfgs (may be null).
std::string SolverReportText(const TrainingSummary* adam, const LbfgsSummary* lbfgs);

// False with "<path>: <reason>"; the previous report, if any, is untouched.
bool WriteSolverReport(const std::string& path, const TrainingSummary* adam,
                       const LbfgsSummary* lbfgs, std::string* error);

}  // namespace ssli::solver
