#include "metrics/eval_html_report.h"

#include "io/atomic_file.h"
#include "metrics/audit.h"
#include "metrics/html_report.h"

namespace ssli::metrics {

bool WriteEvalHtmlReport(const EvalSummary& summary, const EvalOptions& options,
                         const std::string& path, std::string* error) {
  constexpr int kWorstScenes = 10;
  HtmlReportInput page;
  page.title = "ssli eval of " + (options.source.empty() ? options.cache_path : options.source);
  page.facts = {{"dataset cache", options.cache_path},
                {"scored", std::to_string(summary.report.scenes) + " of " +
                               std::to_string(summary.cache_scenes) + " cached scenes"},
                {"skipped", std::to_string(summary.scenes_skipped) + " scenes"}};
  page.tables_text = summary.tables + "\n" + summary.per_class_table;
  MetricsJsonOptions with_scenes;
  with_scenes.include_scenes = true;
  page.metrics = MetricsReportJson(summary.report, with_scenes);
  page.worst = WorstScenesJson(WorstScenes(summary.report.per_scene, kWorstScenes));
  page.notes.push_back(
      "No pictures or CAM event list here: an evaluation reads a dataset cache. `ssli audit "
      "--predictions=OUT/predictions.csv --data=SCENE_DIR` draws the worst scenes and lists "
      "every CAM event.");
  return io::WriteFileAtomically(path, RenderHtmlReport(page), error);
}

}  // namespace ssli::metrics
