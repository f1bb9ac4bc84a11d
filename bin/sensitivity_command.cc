// ssli sensitivity: is A2A used? The change of the target's predicted modes
// when the other agents are removed from each scene (or replaced by those
// of the next scene), see study/context_sensitivity.h.
//
//   ssli sensitivity --checkpoint=runs/base/last.ckpt --data=out/val_int/dataset.cache
//                    --out=out/sensitivity [--others=removed|swapped] [--max_scenes=500]
//
// prints the endpoint shift and both forecasts' target metrics and writes
// OUT/context_sensitivity.json (and OUT/edited.cache, the edited scenes).
#include <iostream>

#include <gflags/gflags.h>

#include "bin/command.h"
#include "bin/common_flags.h"
#include "nets/kernels/kernels.h"
#include "study/context_sensitivity.h"

DEFINE_string(checkpoint, "", "checkpoint of `ssli train` (RUN_DIR/last.ckpt)");
DEFINE_string(others, "removed",
              "removed: keep only the target; swapped: the other agents of the next scene");
DEFINE_int32(max_scenes, 0, "measure the first this many scenes of --data (0: all)");

namespace ssli {
namespace {

int RunSensitivity(const std::vector<std::string>&) {
  study::ContextSensitivityOptions options;
  options.checkpoint_path = FLAGS_checkpoint;
  options.cache_path = FLAGS_data;
  options.out_dir = FLAGS_out;
  options.max_scenes = FLAGS_max_scenes;
  if (!study::ParseContextEdit(FLAGS_others, &options.edit)) {
    std::cerr << "ssli sensitivity: --others must be removed or swapped\n";
    return 2;
  }
  std::string error;
  if (!options.IsValid(&error) || FLAGS_threads < 1) {
    std::cerr << "ssli sensitivity: " << (error.empty() ? "threads must be >= 1" : error)
              << " (--checkpoint=CKPT --data=CACHE --out=DIR)\n";
    return 2;
  }
  nets::kernels::SetNumThreads(FLAGS_threads);
  study::ContextSensitivity result;
  if (!study::MeasureContextSensitivity(options, &result, &error)) {
    std::cerr << "ssli sensitivity: " << error << "\n";
    return 1;
  }
  std::cout << result.Report();
  return 0;
}

}  // namespace
}  // namespace ssli

SSLI_REGISTER_COMMAND(sensitivity,
                      "is A2A used: target forecast change when other agents are removed",
                      "data,out,threads", ssli::RunSensitivity);
SSLI_COMMAND_FLAG(sensitivity, threads, "1", "network kernel threads");
SSLI_COMMAND_FLAG(sensitivity, data, "",
                  "the dataset cache to measure on (`ssli cache` or `ssli label` output)");
SSLI_COMMAND_FLAG(sensitivity, out, "",
                  "output directory (edited.cache, context_sensitivity.json)");
