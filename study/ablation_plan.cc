#include "study/ablation_plan.h"

#include <algorithm>
#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "nets/precision.h"
#include "solver/adam_solver.h"
#include "solver/net_variant.h"
#include "study/target_validation.h"

namespace ssli::study {

const std::vector<AblationVariant>& AllAblationVariants() {
  static const std::vector<AblationVariant> variants = {
      {"no_a2a", "No A2A", "no", "no_a2a", "none"},
      {"no_a2a_all", "No A2A + all pretext", "no", "no_a2a", "all"},
      {"baseline", "Baseline", "yes", "baseline", "none"},
      {"rg", "+ range gap", "yes", "baseline", "rg"},
      {"cd", "+ closest distance", "yes", "baseline", "cd"},
      {"dm", "+ direction of movement", "yes", "baseline", "dm"},
      {"ti", "+ type of interaction", "yes", "baseline", "ti"},
      {"all", "+ all four", "yes", "baseline", "all"},
      {"all_learned", "+ all four, learned weights", "yes", "baseline", "all", "uncertainty"},
  };
  return variants;
}

bool FindAblationVariant(const std::string& name, AblationVariant* variant) {
  for (const AblationVariant& v : AllAblationVariants()) {
    if (v.name != name) continue;
    *variant = v;
    return true;
  }
  return false;
}

bool AblationOptions::IsValid(std::string* error) const {
  auto fail = [error](const std::string& message) {
    *error = "ablation options: " + message;
    return false;
  };
  if (train_cache.empty()) return fail("train_cache is required");
  if (val_cache.empty()) return fail("val_cache is required");
  if (out_dir.empty()) return fail("out_dir is required");
  std::set<std::string> seen;
  for (const std::string& name : variants) {
    AblationVariant v;
    if (!FindAblationVariant(name, &v)) {
      std::string known;
      for (const AblationVariant& k : AllAblationVariants()) known += " " + k.name;
      return fail("unknown variant '" + name + "' (known:" + known + ")");
    }
    if (!seen.insert(name).second) return fail("variant '" + name + "' listed twice");
  }
  if (seeds < 1) return fail("seeds must be >= 1");
  if (budget_steps < 1) return fail("budget_steps must be >= 1");
  if (batch_size < 1) return fail("batch_size must be >= 1");
  if (!(learning_rate > 0) || !(decayed_learning_rate > 0)) {
    return fail("learning rates must be > 0");
  }
  if (!(decay_fraction > 0 && decay_fraction <= 1)) return fail("decay_fraction must be in (0, 1]");
  if (net_width < 4 || net_width % 4 != 0) return fail("net_width must be a multiple of 4, >= 4");
  nets::Precision parsed;
  std::string precision_error;
  if (!nets::ParsePrecision(precision, &parsed, &precision_error)) return fail(precision_error);
  nets::A2aInit init;
  if (!nets::ParseA2aInit(a2a_init, &init)) {
    return fail("a2a init '" + a2a_init + "': must be zero or lanegcn");
  }
  if (validation_points < 1) return fail("validation_points must be >= 1");
  if (checkpoint_every < 0) return fail("checkpoint_every must be >= 0");
  return true;
}

std::string AblationOptions::PlanJson() const {
  nlohmann::ordered_json j;
  j["train_cache"] = train_cache;
  j["val_cache"] = val_cache;
  j["nonint_cache"] = nonint_cache;
  j["budget_steps"] = budget_steps;
  j["batch_size"] = batch_size;
  j["learning_rate"] = learning_rate;
  j["decayed_learning_rate"] = decayed_learning_rate;
  j["decay_fraction"] = decay_fraction;
  j["net_width"] = net_width;
  j["validation_points"] = validation_points;
  // Only when not the default, so that f32 studies keep their plan.json.
  if (precision != "f32") j["precision"] = precision;
  // Only when not LaneGCN's, so that the studies made before the option
  // keep their plan.json (and a resume of one with the new default is refused).
  if (a2a_init != "lanegcn") j["a2a_init"] = a2a_init;
  return j.dump(2) + "\n";
}

std::vector<AblationRun> PlanRuns(const AblationOptions& options) {
  std::vector<AblationRun> runs;
  for (int seed = 1; seed <= options.seeds; ++seed) {
    for (const AblationVariant& v : AllAblationVariants()) {
      if (!options.variants.empty() && std::find(options.variants.begin(), options.variants.end(),
                                                 v.name) == options.variants.end()) {
        continue;
      }
      AblationRun run;
      run.variant = v;
      run.seed = seed;
      run.key = v.name + ".seed" + std::to_string(seed);
      run.run_dir = options.out_dir + "/runs/" + v.name + "/seed" + std::to_string(seed);
      run.result_path = options.out_dir + "/results/" + run.key + ".json";
      runs.push_back(std::move(run));
    }
  }
  return runs;
}

bool MakeRunTrainingOptions(const AblationOptions& options, const AblationRun& run,
                            solver::NetTrainingOptions* training, int64_t train_scenes,
                            std::string* error) {
  solver::NetTrainingOptions t;
  t.train_cache = options.train_cache;
  t.val_cache = options.val_cache;
  t.validation = TargetValidationScorer();
  t.run_dir = run.run_dir;
  if (!solver::MakeNetVariant(run.variant.variant, run.variant.pretext, run.variant.task_weighting,
                              &t.net, &t.weights, error) ||
      (options.net_width != 128 && !solver::SetNetWidth(options.net_width, &t.net, error)) ||
      !solver::SetA2aInit(options.a2a_init, &t.net, error)) {
    return false;
  }
  t.adam.batch_size = options.batch_size;
  t.adam.seed = static_cast<uint64_t>(run.seed);
  t.adam.learning_rate = options.learning_rate;
  t.adam.decayed_learning_rate = options.decayed_learning_rate;
  t.adam.decay_at_iteration =
      static_cast<int64_t>(std::llround(options.decay_fraction * options.budget_steps));
  t.adam.max_iterations = options.budget_steps;
  // Enough epochs for the budget; max_iterations ends the run.
  const int64_t per_epoch = solver::BatchesPerEpoch(t.adam, std::max<int64_t>(train_scenes, 1));
  t.adam.max_epochs = static_cast<int>((options.budget_steps + per_epoch - 1) / per_epoch);
  t.threads = 1;
  t.validate_every_epochs = 0;  // the learning curve is step-based; the end is always validated
  t.validate_every_iterations =
      std::max<int64_t>(1, options.budget_steps / options.validation_points);
  t.checkpoint_every_iterations = options.checkpoint_every;
  t.log_every_iterations = 10;
  t.show_progress = false;
  *training = std::move(t);
  return training->IsValid(error);
}

}  // namespace ssli::study
