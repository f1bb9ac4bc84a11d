// What `ssli train` prints when TrainNetwork returns: the training and
// validation sets, the solver's BriefReport, the last validation, the
// throughput and parallel layout, the time in MPI collectives (under
// mpirun) and where the run's files are; for a resumed run that was
// already complete, that nothing changed.
//
//   NetTrainingResult result;
//   if (TrainNetwork(options, &result, &error)) std::cout << NetTrainingReport(options, result);
#pragma once

#include <string>

#include "solver/net_trainer.h"

namespace ssli::solver {

std::string NetTrainingReport(const NetTrainingOptions& options, const NetTrainingResult& result);

}  // namespace ssli::solver
