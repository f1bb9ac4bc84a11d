// `ssli eval --report`: OUT/report.html (metrics/html_report.h) of an
// evaluation: the metric tables, the sortable metrics and per-scene tables,
// the worst scenes per metric. An evaluation reads a dataset cache, not
// scene files, so the page has no pictures and no CAM event list: `ssli
// audit` on the CSV scenes and OUT/predictions.csv gives both.
//
//   if (!ssli::metrics::WriteEvalHtmlReport(summary, options, out_dir + "/report.html", &error))
//   ...
#pragma once

#include <string>

#include "metrics/eval_run.h"

namespace ssli::metrics {

// summary.report.per_scene must be filled (EvalOptions::per_scene_json).
bool WriteEvalHtmlReport(const EvalSummary& summary, const EvalOptions& options,
                         const std::string& path, std::string* error);

}  // namespace ssli::metrics
