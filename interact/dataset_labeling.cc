#include "interact/dataset_labeling.h"

#include <nlohmann/json.hpp>

#include "io/atomic_file.h"
#include "io/cache_metadata.h"
#include "io/output_files.h"

namespace ssli::interact {

bool DatasetLabelingOptions::IsValid(std::string* error) const {
  if (inputs.empty()) {
    *error = "no scene files to label";
    return false;
  }
  if (cache_path.empty() || report_path.empty()) {
    *error = "the labeled cache and the label report need an output path";
    return false;
  }
  if (threads < 1) {
    *error = "threads must be >= 1, got " + std::to_string(threads);
    return false;
  }
  return pairs_path.empty() || io::CheckWritableFilePath(pairs_path, error);
}

std::string LabeledCacheMetadata(const DatasetLabelingOptions& options) {
  nlohmann::ordered_json metadata = io::CacheMetadata(options.frame_mode, options.map);
  metadata["labels"] = 1;
  metadata["select"] = SceneSelectionName(options.selection);
  return io::MetadataText(metadata);
}

bool LabelDataset(const DatasetLabelingOptions& options, DatasetLabelingResult* result,
                  std::string* error) {
  *result = DatasetLabelingResult();
  if (!options.IsValid(error)) return false;
  io::CacheBuildOptions build;
  build.inputs = options.inputs;
  build.output_path = options.cache_path;
  build.map = options.map;
  build.preprocess.frame_mode = options.frame_mode;
  build.jobs = options.threads;
  build.show_progress = options.show_progress;
  build.progress_label = "label";
  build.metadata_json = LabeledCacheMetadata(options);
  // Labels are taken in the cached tensors' frame, with the same actor box.
  LabelOptions label_options;
  label_options.frame_mode = build.preprocess.frame_mode;
  label_options.actor_box = build.preprocess.actor_box;
  LabelingCollector collector(label_options, /*collect_pairs=*/!options.pairs_path.empty(),
                              options.selection);
  build.processor = collector.Processor();
  if (!io::BuildDatasetCache(build, &result->build, error)) return false;
  result->report = collector.Report(result->build);
  io::RemoveStaleTemporaryFiles(options.report_path);
  if (!io::WriteFileAtomically(options.report_path, result->report.ToJson(), error)) return false;
  return options.pairs_path.empty() ||
         io::WriteFileAtomically(options.pairs_path, collector.PairTable(options.inputs), error);
}

}  // namespace ssli::interact
