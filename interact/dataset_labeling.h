// A set of scenes labeled into a dataset cache (docs/design.md §2-§4): what
// `ssli label` runs. Each scene is preprocessed (SPEC §1), labeled in its
// cached target frame (interact/labeling_collector.h), and written with its
// InteractionSection; the LabelReport and, optionally, the candidate table
// (`--dump_pairs`) are written atomically beside it.
//
//   ssli::interact::DatasetLabelingOptions o;
//   o.inputs = ssli::io::ListSceneFiles("data/train", &error);
//   o.map = "data/maps";
//   o.cache_path = "out/train_labels/dataset.cache";
//   o.report_path = "out/train_labels/label_report.json";
//   ssli::interact::DatasetLabelingResult result;
//   if (!ssli::interact::LabelDataset(o, &result, &error)) LOG(ERROR) << error;
//   std::cout << result.report.SummaryTable();
#pragma once

#include <string>
#include <vector>

#include "interact/label_options.h"
#include "interact/label_report.h"
#include "interact/labeling_collector.h"
#include "io/cache_builder.h"
#include "io/preprocess.h"

namespace ssli::interact {

struct DatasetLabelingOptions {
  std::vector<std::string> inputs;  // scene files, labeled and written in this order
  std::string map;                  // file or directory (io::MapCatalog); "" = map-free
  io::FrameMode frame_mode = io::FrameMode::kRobust;
  SceneSelection selection = SceneSelection::kAll;
  int threads = 2;
  std::string cache_path;   // the labeled dataset cache
  std::string report_path;  // label_report.json
  std::string pairs_path;   // the candidate table; "" = none
  bool show_progress = true;

  // Inputs, the two output paths and threads >= 1; a pairs path must be
  // writable (checked before the long build).
  bool IsValid(std::string* error) const;
};

struct DatasetLabelingResult {
  io::CacheBuildSummary build;  // files read, written, skipped (reasons and first messages)
  LabelReport report;           // the labeled scenes' totals (label_report.json)
};

// False with *error if the options are invalid, if the cache cannot be
// built (every scene skipped: nothing is written, an existing cache stays)
// or if a report cannot be written; result->build is filled as far as the
// build got.
bool LabelDataset(const DatasetLabelingOptions& options, DatasetLabelingResult* result,
                  std::string* error);

// The cache header's metadata: frame, map, selection and the labels flag.
std::string LabeledCacheMetadata(const DatasetLabelingOptions& options);

}  // namespace ssli::interact
