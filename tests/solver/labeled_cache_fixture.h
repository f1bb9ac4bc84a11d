// Labeled dataset caches for the solver tests, made by the library exactly
// as `ssli label` makes them (BuildDatasetCache with the LabelingCollector
// processor) from the five real Argoverse samples in tests/data (map-free).
#pragma once

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "interact/label_options.h"
#include "interact/labeling_collector.h"
#include "io/cache_builder.h"

namespace ssli::solver::test {

inline std::string SampleDir() {
  return std::string(SSLI_TEST_DATA_DIR) + "/argoverse_sample/data";
}

// The sample scenes, by file stem, in name order.
inline std::vector<std::string> SampleNames() { return {"2645", "3700", "3828", "3861", "4791"}; }

// Writes `path` from the named samples (in that order; names may repeat
// only if `path` is not needed to hold distinct names). Fails the test on
// error.
inline void WriteLabeledCache(const std::string& path, const std::vector<std::string>& names) {
  io::CacheBuildOptions build;
  for (const std::string& n : names) build.inputs.push_back(SampleDir() + "/" + n + ".csv");
  build.output_path = path;
  build.jobs = 1;
  build.show_progress = false;
  build.metadata_json = "{\"labels\":1}";
  interact::LabelOptions label_options;
  label_options.frame_mode = build.preprocess.frame_mode;
  label_options.actor_box = build.preprocess.actor_box;
  interact::LabelingCollector collector(label_options, /*collect_pairs=*/false);
  build.processor = collector.Processor();
  io::CacheBuildSummary summary;
  std::string error;
  ASSERT_TRUE(io::BuildDatasetCache(build, &summary, &error)) << error;
  ASSERT_EQ(summary.scenes_written, static_cast<int>(names.size())) << summary.Table();
}

// The SUMO fixture (tests/data/sumo_fixture: scenes with vector maps).
inline std::string SumoDir() { return std::string(SSLI_TEST_DATA_DIR) + "/sumo_fixture"; }

// Writes `path` from the first `count` SUMO fixture scenes (in name order),
// labeled with their maps.
inline void WriteLabeledSumoCache(const std::string& path, int count) {
  io::CacheBuildOptions build;
  std::string error;
  build.inputs = io::ListSceneFiles(SumoDir() + "/val", &error);
  ASSERT_GE(static_cast<int>(build.inputs.size()), count) << error;
  build.inputs.resize(count);
  build.map = SumoDir() + "/maps";
  build.output_path = path;
  build.jobs = 1;
  build.show_progress = false;
  build.metadata_json = "{\"labels\":1}";
  interact::LabelOptions label_options;
  label_options.frame_mode = build.preprocess.frame_mode;
  label_options.actor_box = build.preprocess.actor_box;
  interact::LabelingCollector collector(label_options, /*collect_pairs=*/false);
  build.processor = collector.Processor();
  io::CacheBuildSummary summary;
  ASSERT_TRUE(io::BuildDatasetCache(build, &summary, &error)) << error;
  ASSERT_EQ(summary.scenes_written, count) << summary.Table();
}

// A cache without interaction labels (plain `ssli cache`).
inline void WritePlainCache(const std::string& path, const std::vector<std::string>& names) {
  io::CacheBuildOptions build;
  for (const std::string& n : names) build.inputs.push_back(SampleDir() + "/" + n + ".csv");
  build.output_path = path;
  build.jobs = 1;
  build.show_progress = false;
  io::CacheBuildSummary summary;
  std::string error;
  ASSERT_TRUE(io::BuildDatasetCache(build, &summary, &error)) << error;
  ASSERT_EQ(summary.scenes_written, static_cast<int>(names.size())) << summary.Table();
}

}  // namespace ssli::solver::test
