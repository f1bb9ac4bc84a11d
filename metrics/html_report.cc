#include "metrics/html_report.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <set>
#include <sstream>

namespace ssli::metrics {
namespace {

using Json = nlohmann::json;

std::string Escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Inline: sortable tables. A cell's data-sort (if present) is its sort key;
// a column sorts numerically when every non-empty key is a number; empty
// keys (unavailable values) stay last in both directions.
constexpr const char* kScript = R"JS(
document.querySelectorAll('table.sortable').forEach(function (table) {
  var headers = table.querySelectorAll('thead th');
  headers.forEach(function (th, column) {
    th.title = 'click to sort';
    th.addEventListener('click', function () {
      var body = table.tBodies[0];
      var rows = Array.prototype.slice.call(body.rows);
      var ascending = th.getAttribute('aria-sort') !== 'ascending';
      headers.forEach(function (h) { h.removeAttribute('aria-sort'); });
      th.setAttribute('aria-sort', ascending ? 'ascending' : 'descending');
      function key(row) {
        var c = row.cells[column];
        if (!c) return '';
        return c.hasAttribute('data-sort') ? c.getAttribute('data-sort') : c.textContent.trim();
      }
      var numeric = rows.every(function (r) { var k = key(r); return k === '' || !isNaN(Number(k)); });
      rows.sort(function (a, b) {
        var x = key(a), y = key(b);
        if (x === '' || y === '') return (x === '') - (y === '');
        var d = numeric ? Number(x) - Number(y) : x.localeCompare(y);
        return ascending ? d : -d;
      });
      rows.forEach(function (r) { body.appendChild(r); });
    });
  });
});
// "its CAM events" under a picture: mark that scene's event rows.
document.querySelectorAll('a[data-events]').forEach(function (a) {
  a.addEventListener('click', function () {
    document.querySelectorAll('tr.highlight').forEach(function (r) { r.classList.remove('highlight'); });
    document.querySelectorAll('tr.' + a.getAttribute('data-events')).forEach(function (r) {
      r.classList.add('highlight');
    });
  });
});
)JS";

constexpr const char* kStyle = R"CSS(
body { font-family: sans-serif; margin: 1.5em; color: #1b1b1b; background: #fff; }
h1 { font-size: 1.4em; } h2 { font-size: 1.15em; margin-top: 2em; border-bottom: 1px solid #ccc; }
pre { background: #f6f6f2; padding: 0.8em; overflow-x: auto; font-size: 0.85em; }
table { border-collapse: collapse; margin: 0.6em 0; font-size: 0.85em; }
th, td { border: 1px solid #d4d4d4; padding: 0.2em 0.5em; text-align: right; }
td.text, th { text-align: left; }
th { background: #eeeeea; cursor: pointer; user-select: none; }
th[aria-sort=ascending]::after { content: " \25B2"; } th[aria-sort=descending]::after { content: " \25BC"; }
tr:target, tr.highlight { background: #fff3b0; }
.centre { color: #c00000; } .box { color: #7b2fbf; }
figure { display: inline-block; margin: 0.8em; vertical-align: top; }
figure svg { width: 540px; height: auto; }
figure:target { outline: 3px solid #f0b400; }
figcaption { font-size: 0.85em; max-width: 540px; }
.worst { display: inline-table; margin-right: 1.5em; vertical-align: top; }
dl { display: grid; grid-template-columns: max-content auto; gap: 0.1em 1em; font-size: 0.9em; }
dt { font-weight: bold; }
)CSS";

std::string Number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf,
                std::fabs(v - std::round(v)) < 1e-12 && std::fabs(v) < 1e15 ? "%.0f" : "%.3f", v);
  return buf;
}

// One <td>: numbers right-aligned with their full value as the sort key,
// null as "n/a" sorting last, text escaped.
std::string Cell(const Json& v) {
  if (v.is_number()) {
    const double d = v.get<double>();
    if (!std::isfinite(d)) return "<td data-sort=\"\">n/a</td>";
    return "<td data-sort=\"" + Json(d).dump() + "\">" + Number(d) + "</td>";
  }
  if (v.is_null()) return "<td data-sort=\"\">n/a</td>";
  if (v.is_boolean())
    return std::string("<td class=\"text\">") + (v.get<bool>() ? "yes" : "no") + "</td>";
  if (v.is_string()) return "<td class=\"text\">" + Escaped(v.get<std::string>()) + "</td>";
  return "<td class=\"text\">" + Escaped(v.dump()) + "</td>";
}

// Scene name cell: links to its row and, when drawn, to its picture.
std::string SceneCell(const std::string& scene, const std::set<std::string>& drawn) {
  const std::string id = HtmlIdFragment(scene);
  std::string cell = "<td class=\"text\" data-sort=\"" + Escaped(scene) + "\"><a href=\"#row-" +
                     id + "\">" + Escaped(scene) + "</a>";
  if (drawn.count(scene)) cell += " <a href=\"#picture-" + id + "\">[picture]</a>";
  return cell + "</td>";
}

void HeaderRow(std::ostream& out, const std::vector<std::string>& names) {
  out << "<thead><tr>";
  for (const std::string& n : names) out << "<th>" << Escaped(n) << "</th>";
  out << "</tr></thead>\n";
}

// The top-level scalar values of metrics.json, then those of "curated" and
// "counts", as (name, value) rows.
void MetricsTable(std::ostream& out, const Json& metrics) {
  out << "<table id=\"metrics\" class=\"sortable\">\n";
  HeaderRow(out, {"set", "metric", "value"});
  out << "<tbody>\n";
  const std::pair<const char*, const Json*> sets[] = {
      {"all scenes", &metrics},
      {"curated", metrics.contains("curated") ? &metrics["curated"] : nullptr},
      {"counts", metrics.contains("counts") ? &metrics["counts"] : nullptr}};
  for (const auto& [set, values] : sets) {
    if (values == nullptr || !values->is_object()) continue;
    for (const auto& [key, value] : values->items()) {
      if (value.is_object() || value.is_array()) continue;
      out << "<tr><td class=\"text\">" << set << "</td><td class=\"text\">" << Escaped(key)
          << "</td>" << Cell(value) << "</tr>\n";
    }
  }
  out << "</tbody></table>\n";
}

// Per-scene rows: scalar fields and one level of objects ("target_6.minFDE").
void ScenesTable(std::ostream& out, const Json& scenes, const std::set<std::string>& drawn) {
  std::vector<std::string> columns;  // in first-seen order
  std::set<std::string> seen;
  auto add = [&](const std::string& c) {
    if (seen.insert(c).second) columns.push_back(c);
  };
  for (const Json& s : scenes) {
    for (const auto& [key, value] : s.items()) {
      if (key == "scene" || value.is_array()) continue;
      if (!value.is_object()) {
        add(key);
        continue;
      }
      for (const auto& [sub, v] : value.items())
        if (!v.is_object() && !v.is_array()) add(key + "." + sub);
    }
  }
  out << "<table id=\"scenes\" class=\"sortable\">\n";
  std::vector<std::string> header = {"scene"};
  header.insert(header.end(), columns.begin(), columns.end());
  HeaderRow(out, header);
  out << "<tbody>\n";
  for (const Json& s : scenes) {
    const std::string name = s.value("scene", "");
    out << "<tr id=\"row-" << HtmlIdFragment(name) << "\">" << SceneCell(name, drawn);
    for (const std::string& c : columns) {
      const size_t dot = c.find('.');
      const Json* v = nullptr;
      if (dot == std::string::npos) {
        if (s.contains(c)) v = &s[c];
      } else if (s.contains(c.substr(0, dot)) && s[c.substr(0, dot)].is_object() &&
                 s[c.substr(0, dot)].contains(c.substr(dot + 1))) {
        v = &s[c.substr(0, dot)][c.substr(dot + 1)];
      }
      out << (v ? Cell(*v) : std::string("<td data-sort=\"\"></td>"));
    }
    out << "</tr>\n";
  }
  out << "</tbody></table>\n";
}

void EventsTable(std::ostream& out, const Json& centre, const Json& box,
                 const std::set<std::string>& drawn) {
  static const char* kFields[] = {"K",
                                  "track_a",
                                  "track_b",
                                  "step",
                                  "predicted_distance",
                                  "true_distance",
                                  "true_gap",
                                  "true_relative_speed",
                                  "contact"};
  out << "<table id=\"cam-events\" class=\"sortable\">\n";
  std::vector<std::string> header = {"definition", "scene"};
  header.insert(header.end(), std::begin(kFields), std::end(kFields));
  HeaderRow(out, header);
  out << "<tbody>\n";
  for (const auto& [events, definition, css] :
       {std::tuple<const Json&, const char*, const char*>{centre, "centre distance", "centre"},
        std::tuple<const Json&, const char*, const char*>{box, "box (footprint)", "box"}}) {
    for (const Json& e : events) {
      const std::string scene = e.value("scene", "");
      out << "<tr class=\"event-" << HtmlIdFragment(scene) << "\"><td class=\"text " << css << "\">"
          << definition << "</td>" << SceneCell(scene, drawn);
      for (const char* f : kFields)
        out << (e.contains(f) ? Cell(e[f]) : "<td data-sort=\"\"></td>");
      out << "</tr>\n";
    }
  }
  out << "</tbody></table>\n";
}

}  // namespace

std::string HtmlIdFragment(const std::string& scene) {
  std::string id;
  for (unsigned char c : scene) {
    if (std::isalnum(c) || c == '-') {
      id += static_cast<char>(c);
    } else {
      char buf[4];
      std::snprintf(buf, sizeof buf, "_%02X", c);
      id += buf;
    }
  }
  return id;
}

std::string RenderHtmlReport(const HtmlReportInput& in) {
  std::set<std::string> drawn;
  for (const auto& [scene, svg] : in.pictures) drawn.insert(scene);
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
      << "<title>" << Escaped(in.title) << "</title>\n<style>" << kStyle << "</style>\n</head>\n"
      << "<body>\n<h1>" << Escaped(in.title) << "</h1>\n";
  if (!in.facts.empty()) {
    out << "<dl>\n";
    for (const auto& [k, v] : in.facts)
      out << "<dt>" << Escaped(k) << "</dt><dd>" << Escaped(v) << "</dd>\n";
    out << "</dl>\n";
  }
  out << "<p>Click a column header to sort its table (again to reverse). Scene names link to "
         "their row of the per-scene table and, when drawn, to their picture.</p>\n";
  out << "<h2 id=\"tables\">Metric tables</h2>\n<pre>" << Escaped(in.tables_text) << "</pre>\n";
  MetricsTable(out, in.metrics);
  for (const std::string& note : in.notes) out << "<p>" << Escaped(note) << "</p>\n";

  if (!in.worst.empty()) {
    out << "<h2 id=\"worst\">Worst scenes per metric</h2>\n";
    for (const auto& [metric, list] : in.worst.items()) {
      out << "<table class=\"worst sortable\" data-metric=\"" << Escaped(metric) << "\">\n";
      HeaderRow(out, {"rank", "scene", metric});
      out << "<tbody>\n";
      int rank = 0;
      for (const Json& r : list) {
        ++rank;
        out << "<tr><td data-sort=\"" << rank << "\">" << rank << "</td>"
            << SceneCell(r.value("scene", ""), drawn) << Cell(r.value("value", Json()))
            << "</tr>\n";
      }
      if (list.empty()) out << "<tr><td></td><td class=\"text\">(none)</td><td></td></tr>\n";
      out << "</tbody></table>\n";
    }
  }

  if (!in.cam_events.empty() || !in.box_cam_events.empty()) {
    out << "<h2 id=\"cam\">CAM events</h2>\n<p>Two definitions (SPEC §7): "
           "<span class=\"centre\">centre distance</span> (the predicted centres closer than "
           "d_CAM while the true ones are not) and <span class=\"box\">box (footprint)</span> (the "
           "predicted oriented footprints overlap while the true ones do not). contact: "
           "<b>queued</b> when the true relative speed of the pair is below 1 m/s (a stopped "
           "queue or close following), <b>near_collision</b> otherwise.</p>\n";
    EventsTable(out, in.cam_events, in.box_cam_events, drawn);
  }

  if (in.metrics.contains("scenes")) {
    out << "<h2 id=\"per-scene\">Per-scene metrics</h2>\n";
    ScenesTable(out, in.metrics["scenes"], drawn);
  }

  if (!in.pictures.empty()) {
    out << "<h2 id=\"pictures\">Pictures</h2>\n";
    for (const auto& [scene, svg] : in.pictures) {
      const std::string id = HtmlIdFragment(scene);
      std::string body = svg;
      if (body.rfind("<?xml", 0) == 0) body = body.substr(body.find("?>") + 2);
      out << "<figure id=\"picture-" << id << "\">\n"
          << body << "<figcaption>scene " << Escaped(scene) << ": <a href=\"#row-" << id
          << "\">its metrics</a>";
      if (!in.cam_events.empty() || !in.box_cam_events.empty())
        out << ", <a href=\"#cam\" data-events=\"event-" << id << "\">its CAM events</a>";
      out << "</figcaption>\n</figure>\n";
    }
  }
  out << "<script>" << kScript << "</script>\n</body>\n</html>\n";
  return out.str();
}

}  // namespace ssli::metrics
