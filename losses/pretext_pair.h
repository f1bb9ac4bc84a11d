// The labels a pretext cost scores, one per (target T, interacting agent j)
// pair of the batch, and SPEC §6's averaging: for each target, the mean over
// its scored pairs (1/k_T sum over j in A_T), then the mean over targets.
//
// A pair is scored when its label exists (`valid`; SPEC §4 masks a label
// whose steps are missing) and its target has a best mode (`mode` >= 0).
// Masked pairs are skipped, so k_T counts T's *scored* pairs and a target
// without any scored pair is left out of the mean over targets (rather than
// contributing a 0). A batch without any scored pair costs 0.
//
// `mode` is k*_T, the target's best main-loss mode (FindBestModes), which
// selects which of the K outputs of the pair's pretext head is scored (SPEC
// §6, paper §IV-C). It is piecewise constant in the network outputs, so it
// is a constant of the cost; build the costs after the forward pass.
//
//   std::vector<BestMode> best = FindBestModes(truth, 6, reg);
//   std::vector<RangeGapPair> pairs;
//   for (each pair p) pairs.push_back({.target = t, .mode = best[t].mode,
//                                      .valid = labels.rg_valid, .label = labels.rg});
//   RangeGapCost cost(std::move(pairs), /*num_modes=*/6);
#pragma once

#include <cstdint>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace ssli::losses {

template <typename Label>
struct PretextPairLabel {
  int target = 0;      // T's actor row in the batch: the pairs sharing it form A_T
  int mode = -1;       // k*_T in [0, K); < 0: T has no best mode, not scored
  bool valid = false;  // false: the label is masked, not scored
  Label label{};       // RangeGapCost: metres; the class costs: the class id
};
using RangeGapPair = PretextPairLabel<double>;
using ClassPair = PretextPairLabel<int>;

template <typename Label>
bool IsScored(const PretextPairLabel<Label>& pair) {
  return pair.valid && pair.mode >= 0;
}

// w[p] such that the SPEC §6 average of per-pair losses l[p] is
// sum_p w[p] * l[p]: w[p] = 1 / (G * k_T(p)) for a scored pair, G the number
// of targets with a scored pair and k_T(p) the scored pairs of p's target;
// 0 for a pair that is not scored.
template <typename Label>
std::vector<double> PretextPairWeights(const std::vector<PretextPairLabel<Label>>& pairs) {
  std::unordered_map<int, int> scored_per_target;
  for (const auto& p : pairs) {
    if (IsScored(p)) ++scored_per_target[p.target];
  }
  const double num_targets = static_cast<double>(scored_per_target.size());
  std::vector<double> weights(pairs.size(), 0.0);
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (IsScored(pairs[i])) weights[i] = 1.0 / (num_targets * scored_per_target[pairs[i].target]);
  }
  return weights;
}

// G, the number of targets with a scored pair: the outer normaliser of the
// average (a batch split in shards renormalises by the shards' total).
template <typename Label>
int64_t ScoredTargets(const std::vector<PretextPairLabel<Label>>& pairs) {
  std::unordered_set<int> targets;
  for (const auto& p : pairs) {
    if (IsScored(p)) targets.insert(p.target);
  }
  return static_cast<int64_t>(targets.size());
}

}  // namespace ssli::losses
