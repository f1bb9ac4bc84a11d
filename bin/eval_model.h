// `ssli eval --model`: runs a trained network (solver/predict.h) over the
// scenes of a dataset cache and scores its forecasts with
// metrics/eval_run.h (metrics.json, predictions.csv of every actor, the
// optional Argoverse HDF5 file). Lives in bin/ because it joins solver/
// (the network) and metrics/, which must not depend on each other.
//
//   ssli::EvalModelOptions options;
//   options.checkpoint_path = "runs/base/best.ckpt";
//   options.eval.cache_path = "out/val_labels/dataset.cache";
//   options.eval.out_dir = "out/eval";
//   ssli::EvalSummary summary;
//   std::string error;
//   if (!ssli::EvaluateModelOnCache(options, &summary, &error)) LOG(ERROR) << error;
//   std::cout << summary.tables << summary.BriefReport();
//
// The network's forecasts (city coordinates, softmax probabilities, modes
// in branch order) go into predictions.csv unchanged; every actor row of
// every scene is predicted. eval.threads is both the network's kernel thread
// count and the number of scene-scoring workers (the two alternate).
#pragma once

#include <string>

#include "metrics/eval_run.h"

namespace ssli {

struct EvalModelOptions {
  std::string checkpoint_path;  // an `ssli train` checkpoint (best.ckpt / last.ckpt)
  EvalOptions eval;
  int batch_size = 32;  // scenes per forward pass

  bool IsValid(std::string* error) const;
};

// False with a message for invalid options, an unreadable checkpoint or
// cache, a non-finite network output, or an output that cannot be written.
bool EvaluateModelOnCache(const EvalModelOptions& options, EvalSummary* summary,
                          std::string* error);

}  // namespace ssli
