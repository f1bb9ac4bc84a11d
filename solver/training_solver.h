// Which optimiser a training run uses (NetTrainingOptions::solver): Adam
// over epochs of shuffled batches (adam_solver.h) or Ceres LBFGS on one
// fixed batch (lbfgs_solver.h), each with its name as `ssli train --solver`
// spells it and as run files record it.
//
//   TrainingSolver solver;
//   if (!ParseTrainingSolver("lbfgs", &solver, &error)) ...   // kLbfgs
//   std::string name = TrainingSolverName(solver);             // "lbfgs"
#pragma once

#include <string>

namespace ssli::solver {

enum class TrainingSolver : int { kAdam = 0, kLbfgs };

// "adam", "lbfgs"; "?" for a value outside the enum.
const char* TrainingSolverName(TrainingSolver solver);

// True iff `solver` is one of the enum's values.
bool IsKnownTrainingSolver(TrainingSolver solver);

// The inverse of TrainingSolverName. False with a message naming `name`
// and the choices for any other name.
bool ParseTrainingSolver(const std::string& name, TrainingSolver* solver, std::string* error);

}  // namespace ssli::solver
