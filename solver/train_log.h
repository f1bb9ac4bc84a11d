// RUN_DIR/train_log.jsonl: one JSON object per logged iteration, e.g.
//   {"step":12,"epoch":0,"batch":11,"batch_size":32,"accepted":true,"loss":1.92,
//    "terms":{"trajectory_regression":1.41,"mode_confidence":0.51},
//    "grad_norm":0.83,"grad_norm_blocks":{"actor_net":0.2,"map_net":0.1},
//    "learning_rate":0.001,
//    "time":{"data":0.01,"forward":0.4,"backward":0.7,"update":0.01,"iteration":1.13}}
// "step" is the 1-based iteration over resumes, "loss" the total, "terms"
// each cost term by name, "grad_norm_blocks" the gradient norm per parameter
// block, "time" seconds per phase. Objective-provided extra norms appear as
// "extra_grad_norms". Non-finite numbers (a rejected step's loss) are null.
//
//   TrainLogWriter log;
//   if (!log.Open(run_dir + "/train_log.jsonl", resumed ? state.iteration : -1, &error)) ...
//   TrainLogCallback callback(&log, /*every_n_iterations=*/1);
//   options.callbacks.push_back(&callback);
#pragma once

#include <cstdint>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "solver/iteration_callback.h"
#include "solver/iteration_record.h"

namespace ssli::solver {

// The record as a JSON object, names from the summary (see the header comment).
nlohmann::ordered_json IterationRecordToJson(const IterationRecord& record,
                                             const std::vector<std::string>& term_names,
                                             const std::vector<std::string>& block_names);

class TrainLogWriter {
 public:
  TrainLogWriter() = default;
  ~TrainLogWriter();
  TrainLogWriter(const TrainLogWriter&) = delete;
  TrainLogWriter& operator=(const TrainLogWriter&) = delete;

  // keep_through_step < 0: starts `path` empty (a new run). Otherwise keeps
  // the records whose "step" is <= keep_through_step -- those of the
  // iterations a resumed checkpoint includes -- and drops later ones (logged
  // after that checkpoint, about to be redone). A torn last line (a crash
  // mid-write) is dropped; another malformed line is an error
  // "<path>:<line>: ...". Rewrites the kept part atomically, then appends.
  bool Open(const std::string& path, int64_t keep_through_step, std::string* error);
  // One line, flushed.
  bool Append(const nlohmann::ordered_json& record, std::string* error);
  bool is_open() const { return file_ != nullptr; }

 private:
  std::string path_;
  std::FILE* file_ = nullptr;
};

// Logs every n-th iteration, every rejected one, every epoch end and every
// iteration `force` (if set) asks for (e.g. one just validated).
// `decorate`, if set, may add fields to each record (e.g. validation
// metrics at epoch ends). A write failure aborts the run.
class TrainLogCallback final : public IterationCallback {
 public:
  using Decorator = std::function<void(const IterationContext&, nlohmann::ordered_json*)>;
  using Force = std::function<bool(const IterationContext&)>;
  TrainLogCallback(TrainLogWriter* writer, int64_t every_n_iterations, Decorator decorate = {},
                   Force force = {});
  CallbackReturnType operator()(const IterationContext& context) override;

 private:
  TrainLogWriter* writer_;
  int64_t every_n_;
  Decorator decorate_;
  Force force_;
};

}  // namespace ssli::solver
