#include "solver/solver_report.h"

#include "io/atomic_file.h"

namespace ssli::solver {

std::string SolverReportText(const TrainingSummary* adam, const LbfgsSummary* lbfgs) {
  std::string text;
  if (adam != nullptr) text += adam->FullReport();
  if (lbfgs != nullptr) {
    if (!text.empty()) text += "\n\n";
    text += lbfgs->FullReport();
  }
  return text;
}

bool WriteSolverReport(const std::string& path, const TrainingSummary* adam,
                       const LbfgsSummary* lbfgs, std::string* error) {
  return io::WriteFileAtomically(path, SolverReportText(adam, lbfgs), error);
}

}  // namespace ssli::solver
