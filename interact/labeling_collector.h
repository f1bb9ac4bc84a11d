// Interaction labeling inside a dataset-cache build (`ssli label`): a
// SceneProcessor for BuildDatasetCache (io/cache_builder.h) that labels each
// preprocessed scene in the cached tensors' target frame, stores the
// InteractionSection in the cached scene, and accumulates the LabelReport
// and, optionally, the `--dump_pairs` table.
//
//   ssli::interact::LabelingCollector collector(label_options, /*collect_pairs=*/true);
//   ssli::io::CacheBuildOptions build;
//   build.processor = collector.Processor();   // collector must outlive the build
//   ssli::io::BuildDatasetCache(build, &summary, &error);
//   ssli::interact::LabelReport report = collector.Report(summary);
//   std::string csv = collector.PairTable(build.inputs);
//
// With a selection other than kAll, scenes of the other kind are labeled
// (and counted in the report) but left out of the cache, skipped with
// reason "deselected_interactive" / "deselected_non_interactive" and no
// error message: `ssli label --select=interactive` writes the paper's
// curated set (SPEC §2, §7), `--select=non_interactive` the ni-minFDE set.
//
// Thread-safe: the processor may run on several workers at once.
#pragma once

#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "interact/label_options.h"
#include "interact/label_report.h"
#include "io/cache_builder.h"

namespace ssli::interact {

// Which labeled scenes go into the cache.
enum class SceneSelection { kAll, kInteractive, kNonInteractive };
// "all", "interactive", "non_interactive"; false for another name.
bool ParseSceneSelection(const std::string& name, SceneSelection* selection);

class LabelingCollector {
 public:
  // With `collect_pairs`, every candidate row is kept for PairTable() and
  // far candidates get exact distances (LabelOptions::exact_far_distances).
  LabelingCollector(const LabelOptions& options, bool collect_pairs,
                    SceneSelection selection = SceneSelection::kAll);
  LabelingCollector(const LabelingCollector&) = delete;
  LabelingCollector& operator=(const LabelingCollector&) = delete;

  // Skips a scene whose labeling fails with reason "label_failed".
  io::SceneProcessor Processor();

  // The labeled scenes' totals, with the files read and skipped (by any
  // stage) and the wall time taken from the build summary.
  LabelReport Report(const io::CacheBuildSummary& build) const;

  // Header plus the rows of every labeled scene, scenes in the order of
  // `inputs` (CSV paths; a scene is matched by file stem).
  std::string PairTable(const std::vector<std::string>& inputs) const;

 private:
  bool Process(const io::Scene& scene, const io::VectorMap* map, io::CachedScene* cached,
               std::string* skip_reason, std::string* error);

  LabelOptions options_;
  bool collect_pairs_;
  SceneSelection selection_;
  mutable std::mutex mutex_;
  LabelReport report_;                       // labeled scenes only
  std::map<std::string, std::string> rows_;  // scene name -> its rows
};

}  // namespace ssli::interact
