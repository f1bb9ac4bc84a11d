// LinePlot (study/svg_plot.h): well-formed SVG with one polyline per series
// of >= 2 drawable points, points placed by the axis mapping, non-finite
// and (on a log axis) non-positive points left out, text escaped.
#include "study/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <pugixml.hpp>

namespace ssli::study {
namespace {

std::vector<std::pair<double, double>> Points(const pugi::xml_node& polyline) {
  std::vector<std::pair<double, double>> points;
  std::istringstream in(polyline.attribute("points").value());
  for (std::string item; in >> item;) {
    const size_t comma = item.find(',');
    points.emplace_back(std::stod(item.substr(0, comma)), std::stod(item.substr(comma + 1)));
  }
  return points;
}

TEST(SvgPlotTest, SeriesBecomePolylinesOnTheAxes) {
  LinePlot plot;
  plot.title = "loss <total> & terms";
  plot.x_label = "step";
  plot.series.push_back({"a", {0, 1, 2, 3}, {0, 10, 20, 30}});
  plot.series.push_back({"b", {0, 3}, {30, 0}});
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(plot.ToSvg().c_str()));
  const pugi::xml_node svg = doc.child("svg");
  ASSERT_TRUE(svg);
  std::vector<pugi::xml_node> lines;
  for (pugi::xml_node n : svg.children("polyline")) lines.push_back(n);
  ASSERT_EQ(lines.size(), 2u);
  const auto a = Points(lines[0]), b = Points(lines[1]);
  ASSERT_EQ(a.size(), 4u);
  ASSERT_EQ(b.size(), 2u);
  // Equal x steps and a straight line y = 10 x: equally spaced pixels.
  EXPECT_NEAR(a[1].first - a[0].first, a[3].first - a[2].first, 0.15);
  EXPECT_NEAR(a[1].second - a[0].second, a[3].second - a[2].second, 0.15);
  EXPECT_LT(a[3].second, a[0].second);  // larger y is higher up
  // Series b runs between the same extremes in the other direction.
  EXPECT_NEAR(b[0].second, a[3].second, 0.15);
  EXPECT_NEAR(b[1].second, a[0].second, 0.15);
  EXPECT_NEAR(b[1].first, a[3].first, 0.15);
  bool title_found = false;
  for (pugi::xml_node t : svg.children("text")) {
    title_found |= std::string(t.child_value()) == "loss <total> & terms";
  }
  EXPECT_TRUE(title_found);
}

TEST(SvgPlotTest, UndrawablePointsAreLeftOut) {
  LinePlot plot;
  plot.log_y = true;
  const double nan = std::nan("");
  plot.series.push_back({"with gaps", {1, 2, 3, 4, 5}, {1, nan, 0, 100, -1}});
  plot.series.push_back({"single", {1, 2}, {10, 0}});
  plot.series.push_back({"empty", {1}, {0}});
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(plot.ToSvg().c_str()));
  const pugi::xml_node svg = doc.child("svg");
  std::vector<pugi::xml_node> lines;
  for (pugi::xml_node n : svg.children("polyline")) lines.push_back(n);
  ASSERT_EQ(lines.size(), 1u);
  EXPECT_EQ(Points(lines[0]).size(), 2u);  // y = 1 and y = 100
  int circles = 0;
  for (pugi::xml_node n : svg.children("circle")) circles += static_cast<bool>(n);
  EXPECT_EQ(circles, 1);  // "single" keeps one point
  // Log axis over two decades: the labels 1, 10 and 100 are drawn.
  std::vector<std::string> labels;
  for (pugi::xml_node t : svg.children("text")) labels.push_back(t.child_value());
  for (const char* decade : {"1", "10", "100"}) {
    EXPECT_NE(std::find(labels.begin(), labels.end(), decade), labels.end()) << decade;
  }
}

TEST(SvgPlotTest, AnEmptyPlotIsStillAnImage) {
  LinePlot plot;
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(plot.ToSvg().c_str()));
  EXPECT_TRUE(doc.child("svg"));
  EXPECT_NE(plot.ToSvg().find("no data"), std::string::npos);
}

TEST(SvgPlotTest, RightAxisSeriesSpansThePlotOnItsOwnRange) {
  // Metres 0..30 on the left, a fraction 0..1 on the right: on one axis the
  // fraction would be a flat line at the bottom; on its own it spans the
  // same pixels as the metres.
  LinePlot plot;
  plot.y2_label = "MR_6 (fraction)";
  plot.series.push_back({"minFDE_6 (m)", {1, 2}, {0, 30}});
  plot.series.push_back({"MR_6", {1, 2}, {0, 1}, /*right_axis=*/true});
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(plot.ToSvg().c_str()));
  std::vector<pugi::xml_node> lines;
  for (pugi::xml_node n : doc.child("svg").children("polyline")) lines.push_back(n);
  ASSERT_EQ(lines.size(), 2u);
  const auto metres = Points(lines[0]), fraction = Points(lines[1]);
  EXPECT_NEAR(fraction[0].second, metres[0].second, 0.15);
  EXPECT_NEAR(fraction[1].second, metres[1].second, 0.15);
  bool label = false;
  for (pugi::xml_node t : doc.child("svg").children("text"))
    label = label || std::string(t.child_value()) == "MR_6 (fraction)";
  EXPECT_TRUE(label);
}

TEST(SvgPlotTest, LegendIsNeverClipped) {
  LinePlot plot;
  const std::string name(64, 'n');
  plot.series.push_back({"baseline + " + name, {1, 2}, {1, 2}});
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_string(plot.ToSvg().c_str()));
  const double width = doc.child("svg").attribute("width").as_double();
  for (pugi::xml_node t : doc.child("svg").children("text")) {
    if (std::string(t.child_value()).rfind("baseline + ", 0) != 0) continue;
    // At most ~7 px per character of the 12 px font.
    EXPECT_LE(t.attribute("x").as_double() + 7.0 * std::string(t.child_value()).size(), width);
  }
}

}  // namespace
}  // namespace ssli::study
