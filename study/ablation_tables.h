// The ablation study's tables (paper Tables I and II, SPEC §8) from the
// runs' results files (study/ablation_worker.h), as Markdown and JSON:
//   Table I   target agent on the curated validation set: minFDE_1,
//             minFDE_6, MR_6 (%), and the minFDE_6 improvement over the
//             baseline (percent of the baseline's mean; positive = better);
//   Table II  i-minFDE_6 all / strong and CAM_6 (curated validation),
//             ni-minFDE_6 (the non-interactive validation set), each with
//             its improvement over the baseline in parentheses;
//   per class minFDE_6 of all agents of each agent class (car, truck, bus,
//             bicycle, pedestrian) on the curated validation set, where
//             the evaluations carry "per_class" (beyond the paper);
//   paired    each variant against the baseline *of the same seed* (same
//             initial weights and batch order, so the seed's own luck
//             cancels): per seed the improvement in percent of that seed's
//             baseline, then mean +- std over the shared seeds and the
//             number of seeds on which the variant is better, for
//             minFDE_6, i-minFDE_6 all, ni-minFDE_6 and CAM_6;
//   control   SPEC §6's stop-gradient check: per seed, whether no_a2a and
//             no_a2a_all ended with bit-identical backbones (hash) and
//             identical metrics.
// Each cell is mean +- sample standard deviation over the variant's seeds
// ("-" for the deviation of a single seed). Rows follow the order in
// which variants first appear in `results` (the plan's table order).
//
//   std::vector<nlohmann::json> results = ...;   // DIR/results/*.json
//   AblationTables tables = MakeAblationTables(results);
//   std::cout << tables.table1_markdown << tables.table2_markdown;
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace ssli::study {

// Mean and sample standard deviation (n - 1) of the finite values; NaN mean
// without any, NaN deviation with fewer than two.
struct SeedStatistic {
  double mean = 0;
  double std = 0;
  int n = 0;
};
SeedStatistic SummarizeSeeds(const std::vector<double>& values);

struct AblationTables {
  std::string table1_markdown;
  std::string table2_markdown;
  std::string per_class_markdown;  // empty when the results carry no per-class metrics
  std::string paired_markdown;     // empty without baseline runs
  nlohmann::ordered_json table1;
  nlohmann::ordered_json table2;
  nlohmann::ordered_json per_class;
  nlohmann::ordered_json paired;
  nlohmann::ordered_json control;  // {"checked": bool, "seeds": [...], "identical": bool}
};

AblationTables MakeAblationTables(const std::vector<nlohmann::ordered_json>& results);

}  // namespace ssli::study
