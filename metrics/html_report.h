// One self-contained HTML page for a person to open: `ssli audit` writes it
// as OUT/report.html (and `ssli eval --report` as OUT/report.html). No
// server, no network, no external script, style sheet or font: the styles
// and the few lines of script (click a column header to sort its table,
// numbers numerically, again to reverse) are inline and the scene pictures
// are inline SVG. Every scene name links to its row of the per-scene table
// and to its picture; each picture links back to its row and its CAM events.
//
//   ssli::metrics::HtmlReportInput page;
//   page.title = "ssli audit of out/predictions.csv";
//   page.metrics = MetricsReportJson(report, {.include_scenes = true});
//   page.pictures["3861"] = svg_text;
//   WriteFileAtomically(dir + "/report.html", ssli::metrics::RenderHtmlReport(page), &error);
//
// Element ids (for links and for tests): table#metrics, table#scenes (row
// tr#row-<scene>), table#cam-events (rows tr.event-<scene>), table.worst
// (one per metric), figure#picture-<scene>; <scene> is the scene name with
// every character outside [A-Za-z0-9-] written as _XX (hex).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace ssli::metrics {

struct HtmlReportInput {
  std::string title;
  std::vector<std::pair<std::string, std::string>> facts;  // shown under the title
  std::string tables_text;  // the metric tables as the command prints them (monospace)
  // MetricsReportJson with "scenes": the top-level values become the sortable
  // table#metrics, "scenes" (numbers, strings and one level of objects,
  // flattened as "target_6.minFDE") the table#scenes.
  nlohmann::json metrics;
  // Arrays of event objects ({"scene", "K", "track_a", ...}); each row is
  // tagged with its definition ("centre distance" or "box (footprint)").
  nlohmann::json cam_events = nlohmann::json::array();
  nlohmann::json box_cam_events = nlohmann::json::array();
  // {"minFDE_6": [{"scene", "value"}, ...], ...}, worst first.
  nlohmann::json worst = nlohmann::json::object();
  std::map<std::string, std::string> pictures;  // scene name -> SVG document
  std::vector<std::string> notes;               // paragraphs under the tables
};

std::string RenderHtmlReport(const HtmlReportInput& input);

// The id fragment of a scene name described above.
std::string HtmlIdFragment(const std::string& scene);

}  // namespace ssli::metrics
