// ssli label: Argoverse-format CSV scenes (+ optional map) -> dataset cache
// with interaction labels (SPEC §2-§4), label_report.json, a summary table,
// and optionally the candidate table (--dump_pairs).
//
//   ssli label --data=data/train --map=data/maps --out=out/train_labels --threads=2
//              --dump_pairs=out/train_pairs.csv [--select=interactive]
//   ssli label ... --out=out/part3 --shard=3/8      (one task of a job array)
//   ssli label --merge=out/part0,...,out/part7 --out=out/train_labels
//
// Writes OUT/dataset.cache (each scene flagged interactive or not in its
// kSectionInteractionLabels section) and OUT/label_report.json.
#include <filesystem>
#include <iostream>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "bin/output_directory.h"
#include "interact/label_options.h"
#include "interact/labeling_collector.h"
#include "io/atomic_file.h"
#include "io/cache_builder.h"
#include "io/cache_merge.h"
#include "io/output_files.h"

DEFINE_string(dump_pairs, "",
              "write one CSV row per SPEC §2 candidate here "
              "(scene,target,other,d_min,oncoming,kept,intent,rg,cd,dm,ti)");

DEFINE_string(select, "all",
              "scenes written to the cache: all, interactive (the curated set, "
              "SPEC §2) or "
              "non_interactive (for ni-minFDE_6); the others are labeled, "
              "counted, left out");

namespace ssli {
namespace {

// --merge: the parts' dataset caches joined into OUT/dataset.cache.
int MergeLabelShards() {
  std::vector<std::string> parts;
  for (const std::string& dir : SplitCommas(FLAGS_merge)) parts.push_back(dir + "/dataset.cache");
  std::error_code ec;
  std::filesystem::create_directories(FLAGS_out, ec);
  std::string error;
  int64_t records = 0;
  const std::string output = FLAGS_out + "/dataset.cache";
  if (ec) error = FLAGS_out + ": " + ec.message();
  if (ec || !io::MergeDatasetCaches(parts, output, &records, &error)) {
    std::cerr << "ssli label: " << error << "\n";
    return 1;
  }
  std::cout << "labeled dataset cache " << output << ": " << records << " scenes from "
            << parts.size() << " parts (each part's label_report.json stays in its directory)\n";
  return records > 0 ? 0 : 1;
}

int RunLabel(const std::vector<std::string>&) {
  if (FLAGS_out.empty()) {
    std::cerr << "ssli label: --out is required\n";
    return 2;
  }
  if (!FLAGS_merge.empty()) {
    if (!FLAGS_data.empty() || !FLAGS_shard.empty()) {
      std::cerr << "ssli label: --merge takes no --data or --shard\n";
      return 2;
    }
    return MergeLabelShards();
  }
  if (FLAGS_data.empty()) {
    std::cerr << "ssli label: --data and --out are required\n";
    return 2;
  }
  std::string error;
  int shard = 0, num_shards = 1;
  if (!FLAGS_shard.empty() && !ParseShardFlag(FLAGS_shard, &shard, &num_shards, &error)) {
    std::cerr << "ssli label: " << error << "\n";
    return 2;
  }
  io::CacheBuildOptions build;
  build.inputs = io::ListSceneFiles(FLAGS_data, &error);
  if (build.inputs.empty()) {
    std::cerr << "ssli label: " << error << "\n";
    return 1;
  }
  // Part K of N: a contiguous run of the sorted files (io/cache_merge.h).
  build.inputs = io::ShardOfFiles(build.inputs, shard, num_shards);
  if (!io::ParseFrameMode(FLAGS_frame, &build.preprocess.frame_mode)) {
    std::cerr << "ssli label: --frame must be robust or paper\n";
    return 2;
  }
  if (!FLAGS_dump_pairs.empty() && !io::CheckWritableFilePath(FLAGS_dump_pairs, &error)) {
    std::cerr << "ssli label: " << error << "\n";
    return 1;
  }
  // Created (and locked) only now that the inputs and flags are known good;
  // removed again if this run fails before writing anything into it.
  OutputDirectory out_dir;
  if (!out_dir.Open(FLAGS_out, &error)) {
    std::cerr << "ssli label: " << error << "\n";
    return 1;
  }
  build.progress_label = "label";
  interact::LabelOptions label_options;
  label_options.frame_mode = build.preprocess.frame_mode;
  label_options.actor_box = build.preprocess.actor_box;
  interact::SceneSelection selection;
  if (!interact::ParseSceneSelection(FLAGS_select, &selection)) {
    std::cerr << "ssli label: --select must be all, interactive or non_interactive\n";
    return 2;
  }
  interact::LabelingCollector collector(label_options, /*collect_pairs=*/!FLAGS_dump_pairs.empty(),
                                        selection);
  build.output_path = FLAGS_out + "/dataset.cache";
  build.map = FLAGS_map;
  build.jobs = FLAGS_threads;
  build.processor = collector.Processor();
  build.metadata_json = "{\"frame\":\"" + FLAGS_frame + "\",\"map\":\"" + FLAGS_map +
                        "\",\"labels\":1,\"select\":\"" + FLAGS_select + "\"}";
  io::CacheBuildSummary summary;
  if (!io::BuildDatasetCache(build, &summary, &error)) {
    if (summary.scenes_read > 0) std::cout << summary.Table();
    std::cerr << "ssli label: " << error << "\n";
    return 1;
  }
  out_dir.Keep();
  const interact::LabelReport report = collector.Report(summary);
  std::cout << "labeled dataset cache " << build.output_path << "\n" << report.SummaryTable();
  for (const auto& e : summary.errors) std::cout << "  skipped: " << e << "\n";
  const std::string report_path = FLAGS_out + "/label_report.json";
  io::RemoveStaleTemporaryFiles(report_path);
  if (!io::WriteFileAtomically(report_path, report.ToJson(), &error) ||
      (!FLAGS_dump_pairs.empty() &&
       !io::WriteFileAtomically(FLAGS_dump_pairs, collector.PairTable(build.inputs), &error))) {
    std::cerr << "ssli label: " << error << "\n";
    return 1;
  }
  return summary.scenes_written > 0 ? 0 : 1;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(label, "label interacting pairs and pretext labels; write a labeled cache",
                      "data,map,out,threads,frame,shard,merge", ssli::RunLabel);
