// `ssli report RUN_DIR`: what a training run did, read back from the files
// the trainer leaves (net_trainer.h): options.json, train_log.jsonl (every
// `ssli train` invocation of a resumed run, each a "session" in the report),
// run_summary.json (the last session's end; the run may still be going
// without it) -- the run's options, how it ended,
// per-epoch means of every cost term with the validation metrics, the cost
// curves' first / last / best values, the gradient norm per parameter
// block with the pretext-only sweep's norms (SPEC §6: nonzero only on A2A
// and the pretext heads), the time split (data / forward / backward /
// update, and validation) and the throughput. Also writes SVG plots of the
// curves into RUN_DIR: loss_curves.svg, gradient_norms.svg,
// pretext_gradient_norms.svg (pretext runs) and validation.svg (with a
// validation set).
//
//   RunReport report;
//   if (!MakeRunReport(run_dir, /*write_plots=*/true, &report, &error)) ...
//   std::cout << report.text;
#pragma once

#include <string>
#include <vector>

namespace ssli::study {

struct RunReport {
  std::string text;
  std::vector<std::string> plots;  // paths written
  // Parsed facts, for callers and tests.
  int64_t steps = 0;             // logged steps
  double scenes_per_second = 0;  // sum of batch sizes / sum of step times
  // Over every logged step: the largest pretext-only gradient norm on a
  // block outside A2A and the pretext heads (0 = confined), or -1 when the
  // log has no pretext norms.
  double max_pretext_norm_outside_a2a = -1;
};

// False with "<file>[:<line>]: <problem>" for a missing options.json or
// train_log.jsonl, a malformed record (a torn last line is skipped), or a
// plot that cannot be written.
bool MakeRunReport(const std::string& run_dir, bool write_plots, RunReport* report,
                   std::string* error);

}  // namespace ssli::study
