// The model variants of the paper's experiments (SPEC §5, §8) by name: the
// network config and loss weights of `--variant={baseline,no_a2a}` with
// `--pretext={none,rg,cd,dm,ti,all or a comma list}`. Each named pretext
// task gets its head and its loss (lambda = 1, paper §V-C). Beyond the
// paper, `--task_weighting=uncertainty` learns the pretext tasks' weights
// (nets::TaskWeighting; default fixed, the paper's).
//
//   nets::NetConfig config;
//   losses::LossWeights weights;
//   if (!MakeNetVariant("no_a2a", "rg,dm", &config, &weights, &error)) ...
//   if (!MakeNetVariant("baseline", "all", "uncertainty", &config, &weights, &error)) ...
#pragma once

#include <array>
#include <string>

#include "losses/loss_weights.h"
#include "nets/net_config.h"

namespace ssli::solver {

// "none" (or empty), "all", or a comma list of the tasks' short names
// (rg / cd / dm / ti, interact/pretext_tasks.h; no repeats) into per-task
// flags in PretextTask order. False with a message.
bool ParsePretextTasks(const std::string& spec, std::array<bool, interact::kNumPretextTasks>* tasks,
                       std::string* error);

// Sets config->use_a2a from `variant` (baseline: A2A; no_a2a: without) and
// the pretext heads plus weights->enabled from `pretext`; other fields are
// kept. False with a message for an unknown name.
bool MakeNetVariant(const std::string& variant, const std::string& pretext, nets::NetConfig* config,
                    losses::LossWeights* weights, std::string* error);
// The same plus config->task_weighting from `task_weighting` ("fixed" or
// "uncertainty"; the five-argument form sets "fixed"). False with a message
// for an unknown name, or learned weights without any pretext task.
bool MakeNetVariant(const std::string& variant, const std::string& pretext,
                    const std::string& task_weighting, nets::NetConfig* config,
                    losses::LossWeights* weights, std::string* error);

// Every width of the network scaled to `width` (SPEC §5: 128): ActorNet
// channels width/4, width/2, width; actor, map and pretext widths `width`.
// For quick experiments and tests. False unless width >= 4 and width % 4 == 0.
bool SetNetWidth(int width, nets::NetConfig* config, std::string* error);

// config->a2a_init from its name: "zero" (the default: each A2A block starts
// as the identity) or "lanegcn" (LaneGCN's init). False for any other name.
bool SetA2aInit(const std::string& name, nets::NetConfig* config, std::string* error);

}  // namespace ssli::solver
