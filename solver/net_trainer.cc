#include "solver/net_trainer.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <memory>
#include <vector>

#include <glog/logging.h>
#include <nlohmann/json.hpp>

#include "interact/pretext_tasks.h"
#include "io/atomic_file.h"
#include "io/output_files.h"
#include "io/output_lock.h"
#include "io/progress.h"
#include "nets/kernels/kernels.h"
#include "nets/parameters.h"
#include "nets/sharded_step.h"
#include "nets/ssli_net.h"
#include "solver/adam_solver.h"
#include "solver/batch_split.h"
#include "solver/checkpoint.h"
#include "solver/checkpoint_callback.h"
#include "solver/cpu_budget.h"
#include "solver/net_architecture.h"
#include "solver/net_objective.h"
#include "solver/predict.h"
#include "solver/replica_check.h"
#include "solver/root_callbacks.h"
#include "solver/seconds_since.h"
#include "solver/shuffle_rng.h"
#include "solver/solver_report.h"
#include "solver/train_log.h"

namespace ssli::solver {
namespace {

using Clock = std::chrono::steady_clock;
using Json = nlohmann::ordered_json;

Json JsonNumber(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json MetricsJson(const ValidationMetrics& m) {
  return Json{{"targets", m.count},
              {"non_finite", m.non_finite},
              {"min_fde_6", JsonNumber(m.min_fde_6)},
              {"miss_rate_6", JsonNumber(m.miss_rate_6)},
              {"min_ade_6", JsonNumber(m.min_ade_6)},
              {"min_fde_1", JsonNumber(m.min_fde_1)}};
}

// Aborts the run when the objective could not read its batch.
class DataErrorCallback final : public IterationCallback {
 public:
  explicit DataErrorCallback(const NetObjective* objective) : objective_(objective) {}
  CallbackReturnType operator()(const IterationContext& context) override {
    if (objective_->data_error().empty()) return CallbackReturnType::kContinue;
    *context.message = "training data: " + objective_->data_error();
    return CallbackReturnType::kAbort;
  }

 private:
  const NetObjective* objective_;
};

// The scorer's metrics on the validation cache at the epoch ends (and
// steps) due.
class ValidationCallback final : public IterationCallback {
 public:
  ValidationCallback(const nets::SsliNet* net, const io::DatasetCacheReader* cache,
                     const ValidationScorer* scorer, int every_epochs, int64_t every_iterations,
                     int batch_size, RankGroup* ranks)
      : ranks_(ranks),
        net_(net),
        cache_(cache),
        scorer_(scorer),
        every_(every_epochs),
        every_iterations_(every_iterations),
        batch_size_(batch_size),
        params_(net->layout()) {}

  CallbackReturnType operator()(const IterationContext& context) override {
    fresh_ = false;
    const IterationRecord& r = context.record;
    const bool epoch_due = every_ > 0 && r.end_of_epoch && (r.epoch + 1) % every_ == 0;
    const bool step_due = every_iterations_ > 0 && r.iteration % every_iterations_ == 0;
    if (cache_ == nullptr || !(epoch_due || step_due)) return CallbackReturnType::kContinue;
    std::string error;
    if (!Validate(context.parameters, &error)) {
      *context.message = "validation: " + error;
      return CallbackReturnType::kAbort;
    }
    return CallbackReturnType::kContinue;
  }

  // Validates `parameters` now; sets metrics() and fresh(). Each rank
  // predicts a contiguous run of whole batches (the batches a single
  // process forms, so every forecast is the same), and the targets'
  // numbers are gathered in record order on every rank: the metrics equal
  // a single process's.
  bool Validate(const float* parameters, std::string* error) {
    const Clock::time_point start = Clock::now();
    std::copy(parameters, parameters + params_.size(), params_.values());
    PredictOptions options;
    options.batch_size = batch_size_;
    const int64_t batches = (cache_->size() + batch_size_ - 1) / batch_size_;
    int64_t first, last;
    RankRange(batches, ranks_->rank(), ranks_->size(), &first, &last);
    for (int64_t r = first * batch_size_; r < std::min<int64_t>(last * batch_size_, cache_->size());
         ++r) {
      options.records.push_back(r);
    }
    std::vector<double> values;  // the scorer's numbers per target
    bool ok = options.records.empty() || PredictScenes(
                                             *net_, params_, *cache_, options,
                                             [this, &values](ScenePrediction&& p, std::string*) {
                                               scorer_->ScoreScene(p, &values);
                                               return true;
                                             },
                                             error);
    ok = ranks_->ExchangeStatus(ok, error);
    std::vector<double> all;
    std::vector<int64_t> offsets;
    ok = ok && ranks_->AllGather(values, &all, &offsets, error);
    seconds_ += SecondsSince(start);
    if (!ok) return false;
    metrics_ = scorer_->Summarize(all);
    fresh_ = true;
    return true;
  }

  bool enabled() const { return cache_ != nullptr; }
  // Whether metrics() were computed at the latest iteration.
  bool fresh() const { return fresh_; }
  const ValidationMetrics& metrics() const { return metrics_; }
  double seconds() const { return seconds_; }

 private:
  RankGroup* ranks_;
  const nets::SsliNet* net_;
  const io::DatasetCacheReader* cache_;
  const ValidationScorer* scorer_;
  int every_;
  int64_t every_iterations_;
  int batch_size_;
  nets::Parameters<float> params_;
  ValidationMetrics metrics_;
  bool fresh_ = false;
  double seconds_ = 0;
};

// The progress line (epoch, step, scenes/s, each term, ETA) and one stdout
// line per epoch end.
class ProgressCallback final : public IterationCallback {
 public:
  ProgressCallback(const ValidationCallback* validation, int64_t total_steps, bool enabled)
      : validation_(validation),
        enabled_(enabled),
        line_("train", total_steps, "steps", enabled, /*interval_seconds=*/0.5) {}

  CallbackReturnType operator()(const IterationContext& context) override {
    const IterationRecord& r = context.record;
    ++done_;
    scenes_ += r.batch_size;
    seconds_ += r.iteration_seconds;
    const double rate = seconds_ > 0 ? scenes_ / seconds_ : 0.0;
    char head[160];
    std::snprintf(head, sizeof head, "epoch %d step %lld | %.1f scenes/s | ", r.epoch,
                  static_cast<long long>(r.iteration), rate);
    char loss[64];
    std::snprintf(loss, sizeof loss, "loss %.4g", r.loss);
    std::string tail = loss;
    for (size_t t = 0; t < r.terms.size() && t < context.summary.term_names.size(); ++t) {
      char term[96];
      std::snprintf(term, sizeof term, " %s %.4g", ShortName(context.summary.term_names[t]),
                    r.terms[t]);
      tail += term;
    }
    if (!r.accepted) tail += " | REJECTED";
    line_.Update(done_, head + tail);
    if (enabled_ && r.end_of_epoch) {
      std::string epoch_line = "epoch " + std::to_string(r.epoch) + " done (step " +
                               std::to_string(r.iteration) + "): " + tail;
      if (validation_->fresh()) epoch_line += " | val " + validation_->metrics().ToString();
      if (::isatty(STDERR_FILENO)) std::fprintf(stderr, "\r\033[K");
      std::cout << epoch_line << std::endl;
    }
    return CallbackReturnType::kContinue;
  }

  void Finish(const std::string& message) { line_.Finish(done_, message); }

 private:
  static const char* ShortName(const std::string& term) {
    if (term == "trajectory_regression") return "reg";
    if (term == "mode_confidence") return "cls";
    for (const interact::PretextTaskInfo& task : interact::kPretextTasks) {
      if (term == task.cost_name) return task.short_name;
    }
    return term.c_str();
  }

  const ValidationCallback* validation_;
  bool enabled_;
  io::ProgressLine line_;
  int64_t done_ = 0;
  int64_t scenes_ = 0;
  double seconds_ = 0;
};

// Measures the time spent in another callback (checkpoint writes, logging).
class TimedCallback final : public IterationCallback {
 public:
  explicit TimedCallback(IterationCallback* inner) : inner_(inner) {}
  CallbackReturnType operator()(const IterationContext& context) override {
    const Clock::time_point start = Clock::now();
    const CallbackReturnType action = (*inner_)(context);
    seconds_ += SecondsSince(start);
    return action;
  }
  double seconds() const { return seconds_; }

 private:
  IterationCallback* inner_;
  double seconds_ = 0;
};

// Ceres calls its callbacks at iteration 0 too, with the starting point (no
// step taken). A step is an LBFGS iteration >= 1, so `--max_steps=5` logs,
// shows and counts 5 steps: iteration 0 is passed to none of `inner`.
class LbfgsStepsOnly final : public IterationCallback {
 public:
  explicit LbfgsStepsOnly(std::vector<IterationCallback*> inner) : inner_(std::move(inner)) {}
  CallbackReturnType operator()(const IterationContext& context) override {
    if (context.record.iteration == 0) return CallbackReturnType::kContinue;
    for (IterationCallback* callback : inner_) {
      const CallbackReturnType action = (*callback)(context);
      if (action != CallbackReturnType::kContinue) return action;
    }
    return CallbackReturnType::kContinue;
  }

 private:
  std::vector<IterationCallback*> inner_;
};

bool AnyEnabled(const losses::LossWeights& w) {
  return std::any_of(w.enabled.begin(), w.enabled.end(), [](bool b) { return b; });
}

// A resumed run must keep what determines its trajectory: the Adam options
// (except the epoch and iteration limits, which may be raised), the loss,
// the training set's size. The architecture is checked by ReadCheckpoint.
bool CheckResumable(const std::string& stored_json, const std::string& current_json,
                    const std::string& path, std::string* error) {
  const Json stored = Json::parse(stored_json, nullptr, /*allow_exceptions=*/false);
  const Json current = Json::parse(current_json, nullptr, /*allow_exceptions=*/false);
  if (!stored.is_object()) {
    *error = path + ": the checkpoint's options are not a training run's";
    return false;
  }
  std::vector<std::string> keys = {"loss", "train_scenes"};
  // Runs from before the digest was recorded are checked by size only.
  if (stored.contains("train_digest")) keys.push_back("train_digest");
  if (current.value("solver", "") == "adam") keys.push_back("adam");
  for (const std::string& key : keys) {
    Json a = stored.value(key, Json()), b = current.value(key, Json());
    if (key == "adam" && a.is_object() && b.is_object()) {
      for (const char* free : {"max_epochs", "max_iterations"}) a.erase(free), b.erase(free);
    }
    if (a != b) {
      *error = key == "train_digest"
                   ? path +
                         ": --resume with another training cache: the run was trained on "
                         "scenes with content digest " +
                         a.dump() + ", " + current.value("train_cache", "") + " has " + b.dump()
                   : path + ": --resume with different \"" + key + "\" options: the run has " +
                         a.dump() + ", now " + b.dump() + " (only epochs and max_steps may change)";
      return false;
    }
  }
  // Only the shard count changes the arithmetic (one shard: the kernel
  // thread count too); older runs stored threads alone.
  const int stored_shards = stored.value("shards", stored.value("threads", 1));
  const int current_shards = current.value("shards", 1);
  if (stored_shards != current_shards) {
    LOG(WARNING) << "resuming with " << current_shards << " shards per batch instead of "
                 << stored_shards << ": not bit-identical to an uninterrupted run";
  } else if (current_shards == 1 && stored.value("threads", 0) != current.value("threads", 0)) {
    LOG(WARNING) << "resuming with " << current.value("threads", 0) << " threads instead of "
                 << stored.value("threads", 0) << ": not bit-identical to an uninterrupted run";
  }
  return true;
}

int64_t PlannedAdamSteps(const AdamOptions& adam, int64_t train_scenes) {
  int64_t planned = static_cast<int64_t>(adam.max_epochs) * BatchesPerEpoch(adam, train_scenes);
  if (adam.max_iterations >= 0) planned = std::min(planned, adam.max_iterations);
  return planned;
}

// A new run starts in an empty directory (the lock file aside), so that no
// file of an earlier run (a best.ckpt, a longer log) is mistaken for this
// one's; with `overwrite` the run files of an earlier run are removed first.
bool PrepareFreshRunDirectory(const std::string& run_dir, bool overwrite,
                              const std::vector<std::string>& caller_files, std::string* error) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (overwrite) {
    for (const char* name : kRunFiles) {
      fs::remove(run_dir + "/" + name, ec);
      if (ec) {
        *error = run_dir + "/" + name + ": cannot remove for --overwrite: " + ec.message();
        return false;
      }
    }
  }
  std::vector<std::string> others;
  for (fs::directory_iterator it(run_dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name != io::OutputLock::kDirectoryLockName &&
        std::find(caller_files.begin(), caller_files.end(), name) == caller_files.end()) {
      others.push_back(name);
    }
  }
  if (ec) {
    *error = run_dir + ": cannot list: " + ec.message();
    return false;
  }
  if (others.empty()) return true;
  std::sort(others.begin(), others.end());
  std::string listed;
  for (size_t i = 0; i < others.size() && i < 5; ++i) listed += (i ? ", " : "") + others[i];
  if (others.size() > 5) listed += ", ...";
  *error = run_dir + ": not empty (" + listed + ")" +
           (overwrite ? ": --overwrite removes only a run's own files"
                      : ": pass --resume to continue a run, --overwrite to replace it, or "
                        "choose another --out");
  return false;
}

bool WriteRunSummary(const std::string& path, const NetTrainingResult& result,
                     const std::string& solver, std::string* error) {
  const TrainingSummary& s = result.summary;
  Json j;
  j["solver"] = solver;
  j["termination"] = TerminationTypeName(s.termination_type);
  j["message"] = s.message;
  j["usable"] = s.IsSolutionUsable();
  j["num_parameters"] = result.num_parameters;
  j["train"] = result.train.ToString();
  if (result.val.scenes > 0) j["val"] = result.val.ToString();
  j["first_iteration"] = s.first_iteration;
  j["iterations"] = s.records.size();
  j["accepted"] = s.num_accepted;
  j["rejected"] = s.num_rejected;
  j["scenes_per_second"] = result.scenes_per_second;
  j["parallel"] = result.parallel;
  j["bytes_sent"] = result.bytes_sent;
  j["shards_per_batch"] = result.total_shards;
  j["time"] = {{"data", s.total_times.data},
               {"forward", s.total_times.forward},
               {"backward", s.total_times.backward},
               {"update", s.total_times.update},
               {"validation", result.validation_seconds},
               {"checkpoints", result.checkpoint_seconds},
               {"logging", result.logging_seconds},
               {"communication", result.communication_seconds},
               {"gradient_sum", result.gradient_sum_seconds},
               {"gradient_sum_hidden_fraction", result.hidden_sum_fraction},
               {"total", s.total_time_in_seconds}};
  j["last_validation"] = MetricsJson(result.last_validation);
  j["best_score"] = JsonNumber(result.best_score);
  if (result.ran_lbfgs) j["lbfgs"] = result.lbfgs.ceres.BriefReport();
  if (result.lbfgs_memory_restarted) {
    j["lbfgs_memory"] =
        "restarted: a resumed LBFGS run starts a fresh Ceres solve from the "
        "checkpoint's parameters (the curvature pairs are not checkpointed)";
  }
  return io::WriteFileAtomically(path, j.dump(2) + "\n", error);
}

// The run directory's state against --resume: `resumed` is last.ckpt when
// resuming. False with the reason.
bool CheckRunDirectory(const NetTrainingOptions& o, bool has_last, const std::string& last_path,
                       const std::string& architecture, const std::string& options_json,
                       int64_t train_scenes, Checkpoint* resumed, bool* already_complete,
                       std::string* error) {
  *already_complete = false;
  if (o.resume) {
    if (!has_last) {
      *error = last_path + ": no checkpoint to resume from";
      return false;
    }
    if (!ReadCheckpoint(last_path, architecture, resumed, error) ||
        !CheckResumable(resumed->options_json, options_json, last_path, error)) {
      return false;
    }
    if (o.solver == TrainingSolver::kAdam && !resumed->state.initialized &&
        resumed->state.iteration > 0) {
      *error = last_path +
               ": written by the LBFGS solver, it holds no Adam "
               "state to continue (resume it "
               "with --solver=lbfgs, or start a new run)";
      return false;
    }
    // A run that already did every planned step and wrote its final report:
    // nothing to do. Without the report (killed between its last last.ckpt
    // and run_summary.json) it resumes with no step left, which writes them.
    std::error_code ec;
    *already_complete = o.solver == TrainingSolver::kAdam &&
                        resumed->state.iteration >= PlannedAdamSteps(o.adam, train_scenes) &&
                        std::filesystem::exists(o.run_dir + "/run_summary.json", ec);
  } else if (has_last && !o.overwrite) {
    *error = o.run_dir +
             " already holds a run (last.ckpt): pass --resume to continue it, --overwrite to "
             "replace it, or choose another --out";
    return false;
  }
  return true;
}

double ScenesPerSecond(const TrainingSummary& s) {
  double scenes = 0, seconds = 0;
  for (const IterationRecord& r : s.records) scenes += r.batch_size, seconds += r.iteration_seconds;
  return seconds > 0 ? scenes / seconds : 0.0;
}

// Takes RUN_DIR's lock and removes the temporaries of runs killed mid-write
// (io/output_files.h): they would survive a resume and make a fresh run's
// directory look non-empty.
bool LockAndRemoveStaleTemporaries(const std::string& run_dir, io::OutputLock* lock,
                                   std::string* error) {
  if (!lock->Acquire(run_dir, io::OutputKind::kDirectory, error)) return false;
  for (const char* name : kRunFiles) io::RemoveStaleTemporaryFiles(run_dir + "/" + name);
  return true;
}

}  // namespace

bool NetTrainingOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    *error = message;
    return false;
  };
  if (train_cache.empty()) return fail("no training cache (--train)");
  if (run_dir.empty()) return fail("no run directory (--out)");
  if (!val_cache.empty() && validation == nullptr) {
    return fail("a validation cache needs a validation scorer (NetTrainingOptions::validation)");
  }
  if (!net.IsValid(error)) return false;
  if (!weights.IsValid(error)) return false;
  for (int t = 0; t < interact::kNumPretextTasks; ++t) {
    if (weights.enabled[t] && !net.pretext[t]) {
      return fail(std::string("pretext task ") + interact::kPretextTasks[t].short_name +
                  " is trained but the network has no head for it");
    }
  }
  if (!IsKnownTrainingSolver(solver)) {
    return fail("solver " + std::to_string(static_cast<int>(solver)) + ": must be adam or lbfgs");
  }
  if (!adam.IsValid(error)) return false;
  if (!adam.callbacks.empty())
    return fail("AdamOptions.callbacks must be empty (the trainer sets them)");
  if (lbfgs_max_iterations < 0) return fail("lbfgs_max_iterations must be >= 0");
  if (lbfgs_batch_size < 1) return fail("lbfgs_batch_size must be >= 1");
  if (threads < 1 || threads > kMaxThreads) {
    return fail("threads = " + std::to_string(threads) + ": must be in [1, " +
                std::to_string(kMaxThreads) + "] (more than the CPUs are capped at run time)");
  }
  if (shards < 0 || shards > kMaxThreads) {
    return fail("shards = " + std::to_string(shards) + ": must be in [0, " +
                std::to_string(kMaxThreads) + "]");
  }
  if (check_replicas_every < 0) return fail("check_replicas_every must be >= 0");
  if (gradient_bucket_bytes < 0) return fail("gradient_bucket_bytes must be >= 0");
  if (gradient_last_bucket_bytes < 0) return fail("gradient_last_bucket_bytes must be >= 0");
  if (validate_every_epochs < 0) return fail("validate_every_epochs must be >= 0");
  if (validate_every_iterations < 0) return fail("validate_every_iterations must be >= 0");
  if (validation_batch_size < 1) return fail("validation_batch_size must be >= 1");
  if (checkpoint_every_iterations < 0) return fail("checkpoint_every_iterations must be >= 0");
  if (log_every_iterations < 1) return fail("log_every_iterations must be >= 1");
  return true;
}

std::string NetTrainingOptionsToJson(const NetTrainingOptions& o, const CacheScan& train) {
  Json j;
  j["train_cache"] = o.train_cache;
  j["val_cache"] = o.val_cache;
  j["run_dir"] = o.run_dir;
  j["solver"] = TrainingSolverName(o.solver);
  j["net"] = Json::parse(NetConfigToJson(o.net));
  Json enabled, lambda;
  for (int t = 0; t < interact::kNumPretextTasks; ++t) {
    const char* name = interact::kPretextTasks[t].short_name;
    enabled[name] = o.weights.enabled[t];
    lambda[name] = o.weights.lambda[t];
  }
  j["loss"] = {{"pretext", enabled}, {"lambda", lambda}};
  j["adam"] = Json::parse(AdamOptionsToJson(o.adam));
  j["lbfgs"] = {{"max_iterations", o.lbfgs_max_iterations}, {"batch_size", o.lbfgs_batch_size}};
  j["threads"] = o.threads;
  // What determines the arithmetic: the batch's shard count over all ranks
  // (not how the shards are spread over ranks and threads).
  j["shards"] = LocalShards(o, RankGroup::World().size()) * RankGroup::World().size();
  j["validate_every_epochs"] = o.validate_every_epochs;
  j["validation_batch_size"] = o.validation_batch_size;
  j["validate_every_iterations"] = o.validate_every_iterations;
  j["checkpoint_every_iterations"] = o.checkpoint_every_iterations;
  j["log_every_iterations"] = o.log_every_iterations;
  j["train_scenes"] = train.scenes;
  j["train_digest"] = train.content_digest;
  return j.dump();
}

int LocalShards(const NetTrainingOptions& o, int ranks) {
  CHECK_GE(ranks, 1);
  if (o.shards > 0) return o.shards;
  const int batch = o.solver == TrainingSolver::kLbfgs ? o.lbfgs_batch_size : o.adam.batch_size;
  const int local = nets::DefaultShardCount(batch, ranks * o.threads) / ranks;
  return std::min(local, kMaxThreads);  // as IsValid bounds an explicit count
}

NetObjectiveOptions PrepareTrainingObjective(const NetTrainingOptions& o, RankGroup* ranks) {
  NetObjectiveOptions options;
  options.weights = o.weights;
  options.shards = LocalShards(o, ranks != nullptr ? ranks->size() : 1);
  options.threads = CapThreads(o.threads, nullptr);
  options.ranks = ranks;
  options.gradient_bucket_bytes = o.gradient_bucket_bytes;
  options.gradient_last_bucket_bytes = o.gradient_last_bucket_bytes;
  nets::kernels::SetNumThreads(options.shards == 1 ? options.threads : 1);
  return options;
}

// TrainNetwork for options whose net already has the training cache's
// horizon.
bool TrainNetworkAtCacheHorizon(const NetTrainingOptions& o, NetTrainingResult* result,
                                std::string* error) {
  CHECK(result != nullptr && error != nullptr);
  *result = NetTrainingResult();
  if (!o.IsValid(error)) return false;
  RankGroup& ranks = RankGroup::World();
  const bool root = ranks.is_root();
  const double communication_start = ranks.communication_seconds();
  const double gradient_sum_start = ranks.gradient_sum_seconds();
  const int64_t bytes_start = ranks.bytes_sent();
  const bool lbfgs = o.solver == TrainingSolver::kLbfgs;
  if (lbfgs && ranks.size() > 1) {
    *error = "--solver=lbfgs runs in one process, not under mpirun (" +
             std::to_string(ranks.size()) + " ranks)";
    return false;
  }
  std::string thread_note;
  const int threads = CapThreads(o.threads, &thread_note);
  const int local_shards = LocalShards(o, ranks.size());
  result->total_shards = local_shards * ranks.size();
  result->parallel = RanksAndThreads(ranks.size(), threads);
  if (root && o.show_progress) {
    std::cout << "parallel       " << result->parallel << ", " << result->total_shards
              << (result->total_shards == 1 ? " shard" : " shards") << " per batch ("
              << RankGroup::Description() << ")" << std::endl;
    if (!thread_note.empty()) std::cout << "               " << thread_note << std::endl;
  }
  LOG_IF(INFO, root) << "training with " << result->parallel << ", " << result->total_shards
                     << " shards per batch";

  // Everything is checked before RUN_DIR is touched.
  const bool need_labels = AnyEnabled(o.weights);
  io::DatasetCacheReader train;
  if (!ranks.ExchangeStatus(train.Open(o.train_cache, error), error) ||
      !ScanCacheOnRanks(train, need_labels, ranks, &result->train, error)) {
    return false;
  }
  if (result->train.scenes == 0) {
    *error = o.train_cache + ": empty training set (the cache holds no scenes)";
    return false;
  }
  if (result->train.actors_with_future == 0) {
    *error = o.train_cache + ": no actor has a valid future step: nothing to train on";
    return false;
  }
  // Labels are present (ScanCache checked them) but may label no pair.
  LOG_IF(WARNING, root && need_labels && result->train.interactive_scenes == 0)
      << o.train_cache << ": no interactive scene (k_T >= 1, SPEC §2) among "
      << result->train.scenes << ": the pretext tasks have no pair to learn from and add "
      << "nothing to the loss";
  io::DatasetCacheReader val;
  const bool has_val = !o.val_cache.empty();
  if (has_val) {
    if (!ranks.ExchangeStatus(val.Open(o.val_cache, error), error) ||
        !ScanCacheOnRanks(val, false, ranks, &result->val, error)) {
      return false;
    }
    if (val.horizon() != train.horizon()) {
      *error = o.val_cache + ": validation scenes of horizon " + val.horizon().Name() +
               " (observed + future steps), the training cache's are " + train.horizon().Name();
      return false;
    }
    if (result->val.targets_with_future == 0) {
      *error = o.val_cache + ": no validation target has a valid future step";
      return false;
    }
  }
  const nets::SsliNet net(o.net);
  const std::string architecture = NetArchitecture(net);
  const std::string options_json = NetTrainingOptionsToJson(o, result->train);
  const std::string last_path = CheckpointCallback::LastPath(o.run_dir);
  const std::string best_path = CheckpointCallback::BestPath(o.run_dir);
  std::error_code ec;
  const bool has_last = std::filesystem::exists(last_path, ec);
  Checkpoint resumed;
  bool already_complete = false;
  if (!ranks.ExchangeStatus(CheckRunDirectory(o, has_last, last_path, architecture, options_json,
                                              train.size(), &resumed, &already_complete, error),
                            error)) {
    return false;
  }
  if (already_complete) {
    // Nothing to train, but a run killed while rewriting a file after its
    // last step (the final report, a last.ckpt rewrite) left a temporary.
    io::OutputLock lock;
    bool cleaned = true;
    if (root) cleaned = LockAndRemoveStaleTemporaries(o.run_dir, &lock, error);
    if (!ranks.ExchangeStatus(cleaned, error)) return false;
    result->already_complete = true;
    result->completed_steps = resumed.state.iteration;
    return true;  // nothing to do: the run's files stay as they are
  }
  bool created = true;
  if (root) {
    std::filesystem::create_directories(o.run_dir, ec);
    if (ec) *error = o.run_dir + ": " + ec.message(), created = false;
  }
  if (!ranks.ExchangeStatus(created, error)) return false;
  // From here on rank 0 owns RUN_DIR; a rival fails here, before writing
  // anything.
  io::OutputLock lock;
  bool prepared = true;
  if (root) {
    prepared = LockAndRemoveStaleTemporaries(o.run_dir, &lock, error);
    prepared = prepared && (o.resume || PrepareFreshRunDirectory(o.run_dir, o.overwrite,
                                                                 o.caller_files, error));
    // A checkpoint records the options of the run that wrote it; a best.ckpt
    // of the run before a resume (a raised --max_steps or --epochs, the only
    // options that may change) gets this run's, as the uninterrupted run's has.
    if (prepared && o.resume && std::filesystem::exists(best_path, ec)) {
      Checkpoint best;
      prepared = ReadCheckpoint(best_path, architecture, &best, error);
      if (prepared && best.options_json != options_json) {
        best.options_json = options_json;
        prepared = WriteCheckpoint(best_path, best, error);
      }
    }
  }
  if (!ranks.ExchangeStatus(prepared, error)) return false;

  nets::Parameters<float> params(net.layout());
  AdamState state;
  if (o.resume) {
    std::copy(resumed.parameters.begin(), resumed.parameters.end(), params.values());
    state = resumed.state;
  } else {
    params.Initialize(o.adam.seed);
  }
  result->num_parameters = params.size();
  NetObjective objective(&net, &train, PrepareTrainingObjective(o, &ranks));

  // Steps already logged are those the checkpoint includes; LBFGS steps
  // continue that numbering.
  const int64_t first_step = o.resume ? state.iteration : 0;
  TrainLogWriter log;
  const bool opened =
      !root || (log.Open(o.run_dir + "/train_log.jsonl", o.resume ? first_step : -1, error) &&
                io::WriteFileAtomically(o.run_dir + "/options.json",
                                        Json::parse(options_json).dump(2) + "\n", error));
  if (!ranks.ExchangeStatus(opened, error)) return false;

  DataErrorCallback data_errors(&objective);
  ValidationCallback validation(&net, has_val ? &val : nullptr, o.validation,
                                o.validate_every_epochs, o.validate_every_iterations,
                                o.validation_batch_size, &ranks);
  TrainLogCallback log_callback(
      &log, o.log_every_iterations,
      [&validation, lbfgs, first_step](const IterationContext& c, Json* record) {
        if (lbfgs) {
          // Ceres' iteration k >= 1 is the run's step first_step + k - 1
          // (0-based, as Adam's steps); iteration 0 is not logged.
          (*record)["step"] = first_step + c.record.iteration - 1;
          (*record)["solver"] = "lbfgs";
        }
        if (validation.fresh()) (*record)["val"] = MetricsJson(validation.metrics());
      },
      // Every validation is kept, whatever the logging interval.
      [&validation](const IterationContext&) { return validation.fresh(); });
  double best_score = o.resume ? resumed.best_score : std::numeric_limits<double>::infinity();

  int64_t planned = o.lbfgs_max_iterations;
  if (!lbfgs) {
    planned = std::max<int64_t>(0, PlannedAdamSteps(o.adam, train.size()) - state.iteration);
  }
  ProgressCallback progress(&validation, planned, o.show_progress && root);
  TimedCallback timed_log(&log_callback);
  if (!lbfgs) {
    AdamOptions adam = o.adam;
    CheckpointCallbackOptions checkpoint_options;
    checkpoint_options.directory = o.run_dir;
    checkpoint_options.architecture = architecture;
    checkpoint_options.options_json = options_json;
    checkpoint_options.every_n_iterations = o.checkpoint_every_iterations;
    CheckpointScorer scorer;
    if (has_val) {
      scorer = [&validation](const IterationContext&, double* score, std::string*) {
        *score = validation.fresh() ? validation.metrics().min_fde_6
                                    : std::numeric_limits<double>::infinity();
        return true;
      };
    }
    CheckpointCallback checkpoints(checkpoint_options, scorer);
    checkpoints.set_best_score(best_score);
    TimedCallback timed_checkpoints(&checkpoints);
    // The log line before the checkpoint: a checkpoint never covers a step
    // whose line is missing (TrainLogWriter::Open drops lines past it).
    RootCallbacks root_callbacks(&ranks, {&timed_log, &timed_checkpoints, &progress});
    ReplicaCheck replicas(&ranks, o.check_replicas_every);
    adam.callbacks = {&data_errors, &validation, &root_callbacks, &replicas};
    SolveAdam(adam, &objective, params.values(), &state, &result->summary);
    best_score = checkpoints.best_score();
    result->checkpoint_seconds = timed_checkpoints.seconds();
  } else {
    // One fixed batch drawn with the seed.
    std::vector<int64_t> samples = ShuffleRng(o.adam.seed).Permutation(train.size());
    samples.resize(std::min<int64_t>(o.lbfgs_batch_size, train.size()));
    std::sort(samples.begin(), samples.end());
    LbfgsOptions lbfgs_options;
    lbfgs_options.ceres.max_num_iterations = o.lbfgs_max_iterations;
    lbfgs_options.ceres.logging_type = ceres::SILENT;
    LbfgsStepsOnly steps({&timed_log, &progress});
    lbfgs_options.callbacks = {&data_errors, &steps};
    if (!lbfgs_options.IsValid(error)) return false;
    SolveLbfgs(lbfgs_options, &objective, samples, params.values(), &result->lbfgs);
    result->ran_lbfgs = true;
    result->lbfgs_memory_restarted = o.resume;
    // Iteration 0 is the starting point, not a step (its cost stays in
    // Ceres' report as the initial cost).
    auto& records = result->lbfgs.training.records;
    if (!records.empty() && records.front().iteration == 0) {
      result->lbfgs.training.num_accepted -= records.front().accepted;
      records.erase(records.begin());
    }
    result->summary = result->lbfgs.training;
    // LBFGS keeps no Adam state, only the step count (so that a resumed
    // LBFGS run continues the log's numbering). Ceres' LBFGS memory (the
    // curvature pairs) is not checkpointed: a resumed LBFGS run starts a
    // fresh Ceres solve from the checkpoint's parameters (docs/reliability.md).
    state = AdamState();
    state.iteration = first_step + static_cast<int64_t>(result->summary.records.size());
  }
  result->logging_seconds = timed_log.seconds();

  // The run's end: validate the final weights unless the last step did, and
  // keep them in last.ckpt (and in best.ckpt if they are the best).
  if (!result->summary.records.empty()) {
    bool improved = lbfgs && !has_val;
    // A run stopped by --max_steps before its last epoch is validated for
    // its report, but that validation is off the schedule (--val_every) and
    // does not compete for best.ckpt: it keeps the best score, and writes
    // best.ckpt only as a placeholder when no scheduled validation has (the
    // next scheduled one replaces it). A resumed run so leaves best.ckpt and
    // last.ckpt as the uninterrupted run would (docs/reliability.md).
    AdamOptions all_epochs = o.adam;
    all_epochs.max_iterations = -1;
    const bool stopped_early =
        !lbfgs && state.iteration < PlannedAdamSteps(all_epochs, train.size());
    if (has_val && !validation.fresh()) {
      if (!validation.Validate(params.values(), error)) return false;
      if (validation.metrics().min_fde_6 < best_score) {
        if (!stopped_early) {
          best_score = validation.metrics().min_fde_6;
          improved = true;
        } else {
          improved = !std::filesystem::exists(best_path, ec);
        }
      }
    }
    const Clock::time_point checkpoint_start = Clock::now();
    const Checkpoint last{architecture, options_json, best_score,
                          std::vector<float>(params.values(), params.values() + params.size()),
                          state};
    const bool written = !root || (WriteCheckpoint(last_path, last, error) &&
                                   (!improved || WriteCheckpoint(best_path, last, error)));
    if (!ranks.ExchangeStatus(written, error)) return false;
    result->checkpoint_seconds += SecondsSince(checkpoint_start);
  }
  progress.Finish(TerminationTypeName(result->summary.termination_type));

  result->best_score = best_score;
  if (validation.fresh()) result->last_validation = validation.metrics();
  result->validation_seconds = validation.seconds();
  result->scenes_per_second = ScenesPerSecond(result->summary);
  result->communication_seconds = ranks.communication_seconds() - communication_start;
  result->gradient_sum_seconds = ranks.gradient_sum_seconds() - gradient_sum_start;
  result->hidden_sum_fraction = ranks.hidden_sum_fraction();
  result->bytes_sent = ranks.bytes_sent() - bytes_start;
  const bool reported =
      !root || (WriteSolverReport(o.run_dir + "/solver_report.txt",
                                  result->ran_lbfgs ? nullptr : &result->summary,
                                  result->ran_lbfgs ? &result->lbfgs : nullptr, error) &&
                WriteRunSummary(o.run_dir + "/run_summary.json", *result,
                                TrainingSolverName(o.solver), error));
  return ranks.ExchangeStatus(reported, error);
}

int StoredShards(const NetTrainingOptions& o, int ranks) {
  if (!o.resume || o.shards != 0) return o.shards;
  Checkpoint last;
  std::string ignored;  // a missing or unreadable checkpoint is reported by the run itself
  if (!ReadCheckpoint(CheckpointCallback::LastPath(o.run_dir), "", &last, &ignored)) return 0;
  const Json stored = Json::parse(last.options_json, nullptr, /*allow_exceptions=*/false);
  if (!stored.is_object()) return 0;
  // Runs from before "shards" was recorded ran one shard per thread.
  const Json total = stored.value("shards", stored.value("threads", Json()));
  if (!total.is_number_integer() || total.get<int>() < ranks || total.get<int>() % ranks != 0)
    return 0;
  return std::min(total.get<int>() / ranks, kMaxThreads);
}

bool TrainNetwork(const NetTrainingOptions& o, NetTrainingResult* result, std::string* error) {
  NetTrainingOptions run = o;
  run.shards = StoredShards(o, RankGroup::World().size());
  // The network follows the data set's horizon (io/horizon.h): ActorNet
  // reads its observed steps, the header predicts its future steps.
  io::DatasetCacheReader train;
  std::string ignored;  // an unreadable cache is reported by the run itself
  if (train.Open(run.train_cache, &ignored) && train.horizon() != run.net.horizon())
    run.net.set_horizon(train.horizon());
  return TrainNetworkAtCacheHorizon(run, result, error);
}

}  // namespace ssli::solver
