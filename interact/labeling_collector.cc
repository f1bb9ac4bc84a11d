#include "interact/labeling_collector.h"

#include <filesystem>

#include <glog/logging.h>

#include "interact/interaction_section.h"
#include "interact/pair_table.h"
#include "interact/scene_labels.h"
#include "io/dataset_cache.h"

namespace ssli::interact {

bool ParseSceneSelection(const std::string& name, SceneSelection* selection) {
  if (name == "all") {
    *selection = SceneSelection::kAll;
  } else if (name == "interactive") {
    *selection = SceneSelection::kInteractive;
  } else if (name == "non_interactive") {
    *selection = SceneSelection::kNonInteractive;
  } else {
    return false;
  }
  return true;
}

LabelingCollector::LabelingCollector(const LabelOptions& options, bool collect_pairs,
                                     SceneSelection selection)
    : options_(options), collect_pairs_(collect_pairs), selection_(selection) {
  if (collect_pairs_) options_.exact_far_distances = true;
  std::string error;
  CHECK(options_.IsValid(&error)) << error;
}

io::SceneProcessor LabelingCollector::Processor() {
  return [this](const io::Scene& scene, const io::VectorMap* map, io::CachedScene* cached,
                std::string* skip_reason,
                std::string* error) { return Process(scene, map, cached, skip_reason, error); };
}

bool LabelingCollector::Process(const io::Scene& scene, const io::VectorMap* map,
                                io::CachedScene* cached, std::string* skip_reason,
                                std::string* error) {
  if (scene.observation_only) {
    // SPEC §2-§4 labels are made from the future, which the scene lacks.
    *error = scene.name + ": observation-only scene (no future): nothing to label";
    *skip_reason = "observation_only";
    return false;
  }
  SceneLabels labels;
  InteractionSection section;
  // The cached frame, so labels and tensors agree on every frame rule.
  if (!LabelSceneInFrame(scene, map, cached->tensors.frame, options_, &labels, error) ||
      !MakeInteractionSection(scene, labels, cached->tensors, &section, error)) {
    *skip_reason = "label_failed";
    return false;
  }
  cached->sections[io::kSectionInteractionLabels] = EncodeInteractionSection(section);
  std::string rows;
  if (collect_pairs_) AppendPairRows(scene, labels, &rows);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    report_.AddScene(labels);
    if (collect_pairs_) rows_[scene.name] = std::move(rows);
  }
  // SPEC §2: the scene is interactive iff A_T is non-empty.
  const bool interactive = labels.num_kept > 0;
  if (selection_ == SceneSelection::kInteractive && !interactive) {
    error->clear();  // a selection, not a problem: no message (io/cache_builder.h)
    *skip_reason = "deselected_non_interactive";
    return false;
  }
  if (selection_ == SceneSelection::kNonInteractive && interactive) {
    error->clear();
    *skip_reason = "deselected_interactive";
    return false;
  }
  return true;
}

LabelReport LabelingCollector::Report(const io::CacheBuildSummary& build) const {
  std::lock_guard<std::mutex> lock(mutex_);
  LabelReport report = report_;
  report.scenes_read = build.scenes_read;
  report.scenes_skipped.clear();
  for (const auto& [reason, count] : build.skipped) report.scenes_skipped[reason] = count;
  report.seconds = build.seconds;
  return report;
}

std::string LabelingCollector::PairTable(const std::vector<std::string>& inputs) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out = PairTableHeader();
  for (const std::string& path : inputs) {
    auto it = rows_.find(std::filesystem::path(path).stem().string());
    if (it != rows_.end()) out += it->second;
  }
  return out;
}

}  // namespace ssli::interact
