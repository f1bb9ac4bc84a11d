// RenderHtmlReport (metrics/html_report.h): one self-contained page (no
// external script, style, font or image), every input text escaped, the
// tables and their rows, pictures inline with links both ways. The page's
// behaviour in a browser (sorting) is checked by cli.audit_report_html.
#include "metrics/html_report.h"

#include <regex>
#include <string>

#include <gtest/gtest.h>

namespace ssli::metrics {
namespace {

int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

HtmlReportInput Page() {
  HtmlReportInput page;
  page.title = "audit of <preds> & co";
  page.facts = {{"scenes", "data/val"}};
  page.tables_text = "Table I\n  minFDE_6 <1.2>";
  page.metrics = {{"minFDE_6", 1.25},
                  {"MR_6", nullptr},
                  {"counts", {{"scenes", 2}}},
                  {"scenes",
                   {{{"scene", "a<b>"}, {"agents", 3}, {"target_6", {{"minFDE", 2.5}}}},
                    {{"scene", "12"}, {"agents", 5}, {"target_6", {{"minFDE", 0.5}}}}}}};
  page.cam_events = {{{"scene", "12"}, {"K", 6}, {"track_a", "x"}, {"track_b", "y"}, {"step", 4}}};
  page.box_cam_events = {{{"scene", "12"}, {"K", 6}, {"step", 5}, {"contact", "queued"}}};
  page.worst = {
      {"minFDE_6", {{{"scene", "a<b>"}, {"value", 2.5}}, {{"scene", "12"}, {"value", 0.5}}}}};
  page.pictures["12"] =
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"10\" height=\"10\"></svg>\n";
  return page;
}

TEST(HtmlReportTest, IdFragmentsAreUniqueAndSafe) {
  EXPECT_EQ(HtmlIdFragment("3861"), "3861");
  EXPECT_EQ(HtmlIdFragment("a b/c"), "a_20b_2Fc");
  EXPECT_EQ(HtmlIdFragment("a_b"), "a_5Fb");  // so "_20" in a name cannot collide
  EXPECT_NE(HtmlIdFragment("a b"), HtmlIdFragment("a_20b"));
}

TEST(HtmlReportTest, EverythingInOnePageAndEscaped) {
  const std::string html = RenderHtmlReport(Page());
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  // Self-contained: the only URL is the SVG namespace; no src=, no <link>.
  EXPECT_EQ(Count(html, "src="), 0);
  EXPECT_EQ(Count(html, "<link"), 0);
  EXPECT_EQ(Count(html, "@import"), 0);
  EXPECT_EQ(Count(html, "http"), 1) << "only xmlns of the inline svg";
  // Input text never becomes markup.
  EXPECT_EQ(Count(html, "<preds>"), 0);
  EXPECT_EQ(Count(html, "a<b>"), 0);
  EXPECT_NE(html.find("audit of &lt;preds&gt; &amp; co"), std::string::npos);
  EXPECT_NE(html.find("minFDE_6 &lt;1.2&gt;"), std::string::npos);
  EXPECT_NE(html.find("<tr id=\"row-a_3Cb_3E\">"), std::string::npos);
}

TEST(HtmlReportTest, TablesRowsPicturesAndLinks) {
  const std::string html = RenderHtmlReport(Page());
  EXPECT_EQ(Count(html, "<table id=\"metrics\" class=\"sortable\">"), 1);
  EXPECT_EQ(Count(html, "<table id=\"scenes\" class=\"sortable\">"), 1);
  EXPECT_EQ(Count(html, "<table id=\"cam-events\" class=\"sortable\">"), 1);
  EXPECT_EQ(Count(html, "<table class=\"worst sortable\""), 1);
  EXPECT_EQ(Count(html, "<tr id=\"row-"), 2);
  EXPECT_EQ(Count(html, "<tr class=\"event-12\">"), 2);  // one centre, one box event
  EXPECT_EQ(Count(html, ">centre distance</td>"), 1);
  EXPECT_EQ(Count(html, ">box (footprint)</td>"), 1);
  // Scalars of the top level and of "counts"; the per-scene objects flattened.
  EXPECT_NE(html.find("<td class=\"text\">minFDE_6</td><td data-sort=\"1.25\">1.250</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td class=\"text\">MR_6</td><td data-sort=\"\">n/a</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<th>target_6.minFDE</th>"), std::string::npos);
  EXPECT_NE(html.find("<td data-sort=\"2.5\">2.500</td>"), std::string::npos);
  // The drawn scene: its figure inline, linked from its rows and back.
  EXPECT_EQ(Count(html, "<figure id=\"picture-12\">\n<svg"), 1);
  EXPECT_GE(Count(html, "href=\"#picture-12\""), 3);        // scenes, events, worst
  EXPECT_EQ(Count(html, "href=\"#picture-a_3Cb_3E\""), 0);  // not drawn
  EXPECT_NE(html.find("<a href=\"#row-12\">its metrics</a>"), std::string::npos);
  // Every in-page link has its target.
  const std::regex link("href=\"#([^\"]+)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), link); it != std::sregex_iterator();
       ++it) {
    EXPECT_NE(html.find("id=\"" + (*it)[1].str() + "\""), std::string::npos) << (*it)[1].str();
  }
}

}  // namespace
}  // namespace ssli::metrics
