// ssli cache: Argoverse-format CSV scenes (+ optional map) -> dataset cache.
#include <cstdio>
#include <iostream>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "io/atomic_file.h"
#include "io/cache_builder.h"
#include "io/cache_metadata.h"
#include "io/output_files.h"

DEFINE_string(summary_json, "", "also write the build summary as JSON here");

namespace ssli {
namespace {

int RunCache(const std::vector<std::string>&) {
  std::string error;
  io::CacheBuildOptions options;
  if (FLAGS_data.empty() || FLAGS_out.empty()) {
    std::cerr << "ssli cache: --data and --out are required\n";
    return 2;
  }
  options.inputs = io::ListSceneFiles(FLAGS_data, &error);
  if (options.inputs.empty()) {
    std::cerr << "ssli cache: " << error << "\n";
    return 1;
  }
  // Every output path is checked before the (long) build.
  if (!io::CheckWritableFilePath(FLAGS_out, &error) ||
      (!FLAGS_summary_json.empty() && !io::CheckWritableFilePath(FLAGS_summary_json, &error))) {
    std::cerr << "ssli cache: " << error << "\n";
    return 1;
  }
  options.output_path = FLAGS_out;
  options.map = FLAGS_map;
  options.jobs = FLAGS_threads;
  if (!io::ParseFrameMode(FLAGS_frame, &options.preprocess.frame_mode)) {
    std::cerr << "ssli cache: --frame must be robust or paper\n";
    return 2;
  }
  options.metadata_json =
      io::MetadataText(io::CacheMetadata(options.preprocess.frame_mode, FLAGS_map));
  io::CacheBuildSummary summary;
  if (!io::BuildDatasetCache(options, &summary, &error)) {
    if (summary.scenes_read > 0) std::cout << summary.Table();
    std::cerr << "ssli cache: " << error << "\n";
    return 1;
  }
  std::cout << "dataset cache " << FLAGS_out << "\n" << summary.Table();
  for (const auto& e : summary.errors) std::cout << "  skipped: " << e << "\n";
  if (!FLAGS_summary_json.empty() &&
      !io::WriteFileAtomically(FLAGS_summary_json, summary.Json() + "\n", &error)) {
    std::cerr << "ssli cache: " << error << "\n";
    return 1;
  }
  return summary.scenes_written > 0 ? 0 : 1;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(cache, "build a dataset cache from scenes (AV1 CSV, AV2 parquet; + map)",
                      "data,map,out,threads,frame", ssli::RunCache);
