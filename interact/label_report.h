// Totals over a labeling run (`label_report.json`, docs/design.md §4, and the summary
// table `ssli label` prints): scenes read and skipped by reason,
// interactive / non-interactive scenes, candidates, kept and
// oncoming-dropped pairs, intent / CD / DM / TI histograms and the mean and
// standard deviation of RG over kept pairs with a valid RG.
//
//   ssli::interact::LabelReport report;
//   report.AddScene(labels);            // per labeled scene
//   report.AddSkip("wrong_step_count"); // per skipped file
//   report.seconds = elapsed;
//   WriteFileAtomically(dir + "/label_report.json", report.ToJson(), &error);
//   std::cout << report.SummaryTable();
//
// Reports of disjoint scene sets combine with Merge (one per worker thread).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>

#include "interact/label_classes.h"
#include "interact/scene_labels.h"

namespace ssli::interact {

struct LabelReport {
  int64_t scenes_read = 0;                        // files read (labeled or skipped)
  std::map<std::string, int64_t> scenes_skipped;  // reason -> count
  int64_t interactive = 0;
  int64_t non_interactive = 0;
  int64_t candidates = 0;
  int64_t pairs_kept = 0;
  int64_t pairs_dropped_oncoming = 0;
  std::array<int64_t, kNumIntents> intent_hist{};  // over labeled scenes
  std::array<int64_t, kNumCdClasses> cd_hist{};    // over kept pairs, valid labels
  std::array<int64_t, kNumDmClasses> dm_hist{};
  std::array<int64_t, kNumInteractions> ti_hist{};
  int64_t rg_count = 0;  // kept pairs with a valid RG
  double rg_sum = 0.0;
  double rg_sum_squares = 0.0;
  double seconds = 0.0;  // wall time of the run

  // Counts one labeled scene (also as read).
  void AddScene(const SceneLabels& labels);
  // Counts one file that was read but not labeled.
  void AddSkip(const std::string& reason);
  void Merge(const LabelReport& other);

  int64_t ScenesSkipped() const;
  double RgMean() const;  // 0 without RG values
  double RgStd() const;   // population standard deviation

  // JSON object with the keys of docs/design.md §4: scenes_read, scenes_skipped
  // (reason -> count), interactive, non_interactive, candidates, pairs_kept,
  // pairs_dropped_oncoming, intent_hist / cd_hist / dm_hist / ti_hist (class
  // name -> count), rg_mean, rg_std, seconds; plus scenes_per_second.
  std::string ToJson() const;
  // The same figures as an aligned, human-readable table.
  std::string SummaryTable() const;
};

}  // namespace ssli::interact
