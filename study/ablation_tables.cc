#include "study/ablation_tables.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>

namespace ssli::study {
namespace {

using Json = nlohmann::ordered_json;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// A metric of a results file: its path of keys; NaN if absent or null.
double Metric(const Json& result, const std::vector<std::string>& path) {
  const Json* node = &result;
  for (const std::string& key : path) {
    if (!node->is_object() || !node->contains(key)) return kNaN;
    node = &(*node)[key];
  }
  return node->is_number() ? node->get<double>() : kNaN;
}

struct MetricColumn {
  const char* name;  // JSON key and Markdown header
  std::vector<std::string> path;
  double scale;  // 100 for a rate shown in percent
};

// The variants in first-appearance order with their results (seed-major
// results keep the table order).
struct VariantRows {
  std::vector<std::string> order;
  std::map<std::string, std::vector<const Json*>> runs;
};

VariantRows GroupByVariant(const std::vector<Json>& results) {
  VariantRows rows;
  for (const Json& r : results) {
    const std::string v = r.value("variant", "");
    if (!rows.runs.count(v)) rows.order.push_back(v);
    rows.runs[v].push_back(&r);
  }
  return rows;
}

std::string Fixed(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.*f", digits, v);
  return text;
}

std::string Cell(const SeedStatistic& s, int digits) {
  if (s.n == 0) return "-";
  return s.n > 1 ? Fixed(s.mean, digits) + " ± " + Fixed(s.std, digits) : Fixed(s.mean, digits);
}

std::string SignedPercent(double v) {
  if (!std::isfinite(v)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%+.1f %%", v);
  return text;
}

Json StatJson(const SeedStatistic& s, const std::vector<double>& values) {
  Json j;
  j["mean"] = std::isfinite(s.mean) ? Json(s.mean) : Json(nullptr);
  j["std"] = std::isfinite(s.std) ? Json(s.std) : Json(nullptr);
  j["values"] = Json::array();
  for (double v : values) j["values"].push_back(std::isfinite(v) ? Json(v) : Json(nullptr));
  return j;
}

// Improvement of `mean` over the baseline's, percent of the baseline (lower is better).
double Improvement(double mean, double baseline) {
  return std::isfinite(mean) && std::isfinite(baseline) && baseline != 0
             ? 100.0 * (baseline - mean) / baseline
             : kNaN;
}

struct Table {
  std::string markdown;
  Json json;
};

// A row's variant, label, A2A and pretext columns, from its first result.
Json RowIdentity(const std::string& variant, const Json& first) {
  Json row;
  row["variant"] = variant;
  row["label"] = first.value("label", variant);
  row["a2a"] = first.value("a2a", "");
  row["pretext"] = first.value("pretext", "");
  return row;
}

// "| label | a2a | pretext | seeds |" of a Markdown row.
std::string RowStart(const Json& row, int seeds) {
  return "| " + row["label"].get<std::string>() + " | " + row["a2a"].get<std::string>() + " | " +
         row["pretext"].get<std::string>() + " | " + std::to_string(seeds) + " |";
}

// One table: a row per variant, a column per metric (with the improvement
// over the baseline after every column in `improve_all`, else only after
// `improve_column`).
Table MakeTable(const VariantRows& rows, const std::vector<MetricColumn>& columns, bool improve_all,
                int improve_column) {
  std::map<std::string, std::vector<SeedStatistic>> stats;
  std::map<std::string, std::vector<std::vector<double>>> values;
  for (const std::string& v : rows.order) {
    for (const MetricColumn& c : columns) {
      std::vector<double> per_seed;
      for (const Json* r : rows.runs.at(v)) per_seed.push_back(c.scale * Metric(*r, c.path));
      stats[v].push_back(SummarizeSeeds(per_seed));
      values[v].push_back(per_seed);
    }
  }
  const bool has_baseline = stats.count("baseline") > 0;
  Table t;
  t.markdown = "| Model | A2A | Pretext | seeds |";
  std::string rule = "|---|---|---|---|";
  for (size_t c = 0; c < columns.size(); ++c) {
    t.markdown += std::string(" ") + columns[c].name + " |";
    rule += "---|";
    if (!improve_all && static_cast<int>(c) == improve_column) {
      t.markdown += std::string(" Δ ") + columns[c].name + " |";
      rule += "---|";
    }
  }
  t.markdown += "\n" + rule + "\n";
  t.json["baseline"] = has_baseline ? Json("baseline") : Json(nullptr);
  t.json["rows"] = Json::array();
  for (const std::string& v : rows.order) {
    Json row = RowIdentity(v, *rows.runs.at(v).front());
    row["seeds"] = rows.runs.at(v).size();
    t.markdown += RowStart(row, static_cast<int>(rows.runs.at(v).size()));
    for (size_t c = 0; c < columns.size(); ++c) {
      const SeedStatistic& s = stats[v][c];
      const double base = has_baseline ? stats["baseline"][c].mean : kNaN;
      const double gain = Improvement(s.mean, base);
      Json cell = StatJson(s, values[v][c]);
      cell["improvement_pct"] = std::isfinite(gain) ? Json(gain) : Json(nullptr);
      row[columns[c].name] = cell;
      const int digits = columns[c].scale == 100 ? 2 : 3;
      if (improve_all) {
        t.markdown += " " + Cell(s, digits) +
                      (v == "baseline" || !std::isfinite(gain) ? std::string()
                                                               : " (" + SignedPercent(gain) + ")") +
                      " |";
      } else {
        t.markdown += " " + Cell(s, digits) + " |";
        if (static_cast<int>(c) == improve_column) {
          t.markdown += " " + (v == "baseline" ? std::string("-") : SignedPercent(gain)) + " |";
        }
      }
    }
    t.markdown += "\n";
    t.json["rows"].push_back(row);
  }
  return t;
}

// The paired comparison with the baseline (see the header): a row per
// non-baseline variant, a cell per column "mean ± std % (wins/seeds)".
Table MakePairedTable(const VariantRows& rows, const std::vector<MetricColumn>& columns) {
  Table t;
  t.json["rows"] = Json::array();
  if (!rows.runs.count("baseline")) return t;
  std::map<int, const Json*> baseline;
  for (const Json* r : rows.runs.at("baseline")) baseline[r->value("seed", 0)] = r;
  t.markdown = "| Model | A2A | Pretext | seeds |";
  std::string rule = "|---|---|---|---|";
  for (const MetricColumn& c : columns) {
    t.markdown += std::string(" ") + c.name + " |";
    rule += "---|";
  }
  t.markdown += "\n" + rule + "\n";
  for (const std::string& v : rows.order) {
    if (v == "baseline") continue;
    Json row = RowIdentity(v, *rows.runs.at(v).front());
    std::string cells;
    int paired_seeds = 0;
    for (const MetricColumn& c : columns) {
      std::vector<double> gains;
      Json seeds = Json::array();
      int wins = 0;
      for (const Json* r : rows.runs.at(v)) {
        const int seed = r->value("seed", 0);
        const auto b = baseline.find(seed);
        if (b == baseline.end()) continue;
        const double gain = Improvement(Metric(*r, c.path), Metric(*b->second, c.path));
        if (!std::isfinite(gain)) continue;
        gains.push_back(gain);
        seeds.push_back(seed);
        wins += gain > 0;
      }
      const SeedStatistic s = SummarizeSeeds(gains);
      Json cell = StatJson(s, gains);
      cell["seeds"] = seeds;
      cell["wins"] = wins;
      row[c.name] = cell;
      paired_seeds = std::max(paired_seeds, s.n);
      char mean[32];
      std::snprintf(mean, sizeof mean, "%+.1f", s.mean);
      cells += s.n == 0 ? " - |"
                        : " " + (s.n > 1 ? mean + (" ± " + Fixed(s.std, 1)) : std::string(mean)) +
                              " % (" + std::to_string(wins) + "/" + std::to_string(s.n) + ") |";
    }
    row["seeds"] = paired_seeds;
    t.markdown += RowStart(row, paired_seeds) + cells + "\n";
    t.json["rows"].push_back(row);
  }
  return t;
}

Json ControlCheck(const VariantRows& rows) {
  Json control;
  control["checked"] = false;
  if (!rows.runs.count("no_a2a") || !rows.runs.count("no_a2a_all")) return control;
  std::map<int, const Json*> plain;
  for (const Json* r : rows.runs.at("no_a2a")) plain[r->value("seed", 0)] = r;
  bool identical = true;
  control["seeds"] = Json::array();
  for (const Json* r : rows.runs.at("no_a2a_all")) {
    const int seed = r->value("seed", 0);
    auto it = plain.find(seed);
    if (it == plain.end()) continue;
    const bool same_weights =
        r->value("backbone_fnv1a", "a") == it->second->value("backbone_fnv1a", "b");
    const bool same_metrics = (*r)["val"]["curated"] == (*it->second)["val"]["curated"];
    identical = identical && same_weights && same_metrics;
    control["seeds"].push_back(Json{
        {"seed", seed}, {"backbone_identical", same_weights}, {"metrics_identical", same_metrics}});
  }
  control["checked"] = !control["seeds"].empty();
  control["identical"] = identical && !control["seeds"].empty();
  return control;
}

}  // namespace

SeedStatistic SummarizeSeeds(const std::vector<double>& values) {
  SeedStatistic s;
  double sum = 0;
  for (double v : values)
    if (std::isfinite(v)) sum += v, ++s.n;
  s.mean = s.n > 0 ? sum / s.n : kNaN;
  double squares = 0;
  for (double v : values)
    if (std::isfinite(v)) squares += (v - s.mean) * (v - s.mean);
  s.std = s.n > 1 ? std::sqrt(squares / (s.n - 1)) : kNaN;
  return s;
}

AblationTables MakeAblationTables(const std::vector<Json>& results) {
  const VariantRows rows = GroupByVariant(results);
  AblationTables tables;
  const Table one = MakeTable(rows,
                              {{"minFDE_1", {"val", "curated", "minFDE_1"}, 1},
                               {"minFDE_6", {"val", "curated", "minFDE_6"}, 1},
                               {"MR_6 %", {"val", "curated", "MR_6"}, 100}},
                              /*improve_all=*/false, /*improve_column=*/1);
  const Table two = MakeTable(rows,
                              {{"i-minFDE_6 all", {"val", "i_minFDE_6_all"}, 1},
                               {"i-minFDE_6 strong", {"val", "i_minFDE_6_strong"}, 1},
                               {"ni-minFDE_6", {"nonint", "ni_minFDE_6"}, 1},
                               {"CAM_6", {"val", "curated", "CAM_6"}, 1}},
                              /*improve_all=*/true, -1);
  tables.table1_markdown =
      "Table I: target agent, curated validation scenes (mean ± std over seeds)\n\n" + one.markdown;
  tables.table2_markdown =
      "Table II: interacting agents, non-interactive scenes and CAM_6 (improvement over the "
      "baseline)\n\n" +
      two.markdown;
  // Per agent class (beyond the paper): minFDE_6 of every agent of the
  // class with a valid future in the curated validation scenes.
  std::vector<MetricColumn> class_columns;
  for (const char* c : {"car", "truck", "bus", "bicycle", "pedestrian", "unknown"}) {
    bool present = false;
    for (const Json& r : results)
      present = present || !std::isnan(Metric(r, {"val", "per_class", c, "agents", "minFDE_6"}));
    if (present) class_columns.push_back({c, {"val", "per_class", c, "agents", "minFDE_6"}, 1});
  }
  if (!class_columns.empty()) {
    const Table classes = MakeTable(rows, class_columns, /*improve_all=*/true, -1);
    tables.per_class_markdown =
        "Per agent class: minFDE_6 of all agents of each class, curated validation scenes\n\n" +
        classes.markdown;
    tables.per_class = classes.json;
  }
  const Table paired = MakePairedTable(rows, {{"minFDE_6", {"val", "curated", "minFDE_6"}, 1},
                                              {"i-minFDE_6 all", {"val", "i_minFDE_6_all"}, 1},
                                              {"ni-minFDE_6", {"nonint", "ni_minFDE_6"}, 1},
                                              {"CAM_6", {"val", "curated", "CAM_6"}, 1}});
  if (!paired.markdown.empty()) {
    tables.paired_markdown =
        "Paired by seed: improvement over the same seed's baseline, mean ± std over seeds "
        "(seeds on which the variant is better)\n\n" +
        paired.markdown;
  }
  tables.paired = paired.json;
  tables.table1 = one.json;
  tables.table2 = two.json;
  tables.control = ControlCheck(rows);
  return tables;
}

}  // namespace ssli::study
