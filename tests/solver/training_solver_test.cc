// The solver choice of a training run (solver/training_solver.h): names
// round-trip, any other name is refused with the choices.
#include "solver/training_solver.h"

#include <gtest/gtest.h>

namespace ssli::solver {
namespace {

TEST(TrainingSolverTest, NamesRoundTrip) {
  for (TrainingSolver s : {TrainingSolver::kAdam, TrainingSolver::kLbfgs}) {
    TrainingSolver parsed = static_cast<TrainingSolver>(-1);
    std::string error;
    ASSERT_TRUE(ParseTrainingSolver(TrainingSolverName(s), &parsed, &error)) << error;
    EXPECT_EQ(parsed, s);
    EXPECT_TRUE(IsKnownTrainingSolver(s));
  }
  EXPECT_STREQ(TrainingSolverName(TrainingSolver::kAdam), "adam");
  EXPECT_STREQ(TrainingSolverName(TrainingSolver::kLbfgs), "lbfgs");
}

TEST(TrainingSolverTest, UnknownNameIsRefusedWithTheChoices) {
  TrainingSolver parsed = TrainingSolver::kLbfgs;
  std::string error;
  EXPECT_FALSE(ParseTrainingSolver("sgd", &parsed, &error));
  EXPECT_EQ(error, "solver 'sgd': must be adam or lbfgs");
  EXPECT_EQ(parsed, TrainingSolver::kLbfgs);  // untouched
  EXPECT_FALSE(ParseTrainingSolver("Adam", &parsed, &error));
  EXPECT_FALSE(IsKnownTrainingSolver(static_cast<TrainingSolver>(2)));
}

}  // namespace
}  // namespace ssli::solver
