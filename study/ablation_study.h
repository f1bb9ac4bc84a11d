// The ablation study's orchestration (`ssli ablate`, study/ablation_plan.h):
// runs every pending (variant, seed) as a child process `ssli ablate ...
// --worker=<run>` (study/ablation_worker.h), `parallel` at a time, with a
// progress line (steps/s, ETA, each worker's step), then writes the tables
// (study/ablation_tables.h), the learning curves and the qualitative
// figure (study/ablation_figures.h) and prints the tables.
//
// One study per directory: DIR/plan.json fixes the options that define the
// numbers (a later invocation with others is refused), DIR/.lock (flock)
// keeps a second study process out. A failed run is reported with its log
// and the others go on; a killed study resumes where it stopped.
//
//   AblationStudyOptions study;
//   study.plan = ...;  study.parallel = 2;  study.scene_dir = "data/study/val";
//   if (!RunAblationStudy(study, &error)) std::cerr << error;
#pragma once

#include <string>

#include "study/ablation_plan.h"

namespace ssli::study {

struct AblationStudyOptions {
  AblationOptions plan;
  int parallel = 2;       // runs at the same time, one kernel thread each
  std::string scene_dir;  // validation CSV files, for the qualitative figure ("" = none)
  std::string map;        // their map file or directory
  int figure_scenes = 4;  // scenes of the figure where the pretext model gains most
};

// Runs the pending runs and writes the outputs. False with the failed runs
// (the outputs of the finished ones are still written) or another problem.
bool RunAblationStudy(const AblationStudyOptions& study, std::string* error);

// Only the tables and figures of the runs finished so far (no training, no
// lock: safe next to a running study). False without a study in the
// directory or with other options.
bool WriteAblationTables(const AblationStudyOptions& study, std::string* error);

// The arguments of the child that runs `key` with these options.
std::vector<std::string> AblationWorkerArguments(const AblationOptions& options,
                                                 const std::string& key);

}  // namespace ssli::study
