#include "solver/training_solver.h"

namespace ssli::solver {

const char* TrainingSolverName(TrainingSolver solver) {
  switch (solver) {
    case TrainingSolver::kAdam:
      return "adam";
    case TrainingSolver::kLbfgs:
      return "lbfgs";
  }
  return "?";
}

bool IsKnownTrainingSolver(TrainingSolver solver) {
  return solver == TrainingSolver::kAdam || solver == TrainingSolver::kLbfgs;
}

bool ParseTrainingSolver(const std::string& name, TrainingSolver* solver, std::string* error) {
  for (TrainingSolver s : {TrainingSolver::kAdam, TrainingSolver::kLbfgs}) {
    if (name == TrainingSolverName(s)) {
      *solver = s;
      return true;
    }
  }
  *error = "solver '" + name + "': must be adam or lbfgs";
  return false;
}

}  // namespace ssli::solver
