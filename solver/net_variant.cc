#include "solver/net_variant.h"

#include <sstream>

namespace ssli::solver {

bool ParsePretextTasks(const std::string& spec, std::array<bool, interact::kNumPretextTasks>* tasks,
                       std::string* error) {
  std::array<bool, interact::kNumPretextTasks> parsed = {};
  if (spec == "all") {
    parsed.fill(true);
  } else if (!spec.empty() && spec != "none") {
    std::stringstream in(spec);
    for (std::string item; std::getline(in, item, ',');) {
      int task = -1;
      for (int t = 0; t < interact::kNumPretextTasks; ++t) {
        if (item == interact::kPretextTasks[t].short_name) task = t;
      }
      if (task < 0) {
        std::string names;
        for (const interact::PretextTaskInfo& info : interact::kPretextTasks) {
          names += std::string(names.empty() ? "" : ", ") + info.short_name;
        }
        *error = "pretext '" + spec + "': unknown task '" + item +
                 "' (use none, all, or a comma list of " + names + ")";
        return false;
      }
      if (parsed[task]) {
        *error = "pretext '" + spec + "': task '" + item + "' named twice";
        return false;
      }
      parsed[task] = true;
    }
  }
  *tasks = parsed;
  return true;
}

bool MakeNetVariant(const std::string& variant, const std::string& pretext, nets::NetConfig* config,
                    losses::LossWeights* weights, std::string* error) {
  return MakeNetVariant(variant, pretext, "fixed", config, weights, error);
}

bool MakeNetVariant(const std::string& variant, const std::string& pretext,
                    const std::string& task_weighting, nets::NetConfig* config,
                    losses::LossWeights* weights, std::string* error) {
  nets::TaskWeighting weighting;
  if (!nets::ParseTaskWeighting(task_weighting, &weighting)) {
    *error = "task weighting '" + task_weighting + "': must be fixed or uncertainty";
    return false;
  }
  if (variant != "baseline" && variant != "no_a2a") {
    *error = "variant '" + variant + "': must be baseline or no_a2a";
    return false;
  }
  std::array<bool, interact::kNumPretextTasks> tasks;
  if (!ParsePretextTasks(pretext, &tasks, error)) return false;
  if (weighting != nets::TaskWeighting::kFixed &&
      tasks == std::array<bool, interact::kNumPretextTasks>{}) {
    *error = "task weighting '" + task_weighting +
             "' learns the pretext tasks' weights: it needs "
             "--pretext with at least one task (pretext is '" +
             pretext + "')";
    return false;
  }
  config->task_weighting = weighting;
  config->use_a2a = variant == "baseline";
  config->pretext = tasks;
  weights->enabled = tasks;
  return true;
}

bool SetA2aInit(const std::string& name, nets::NetConfig* config, std::string* error) {
  if (!nets::ParseA2aInit(name, &config->a2a_init)) {
    *error = "a2a init '" + name + "': must be zero or lanegcn";
    return false;
  }
  return true;
}

bool SetNetWidth(int width, nets::NetConfig* config, std::string* error) {
  if (width < 4 || width % 4 != 0) {
    *error = "net width " + std::to_string(width) + ": must be a multiple of 4, >= 4";
    return false;
  }
  config->actor_channels = {width / 4, width / 2, width};
  config->actor_width = width;
  config->map_width = width;
  config->pretext_width = width;
  return true;
}

}  // namespace ssli::solver
