#include "study/interaction_curve.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "io/atomic_file.h"

namespace ssli::study {
namespace {

std::string Record(const std::string& variant, int passes, double fde) {
  return R"({"variant":")" + variant + R"(","seed":1,"net_width":64,"scene_passes":)" +
         std::to_string(passes) + R"(,"val":{"minFDE_6":)" + std::to_string(fde) +
         R"(,"CAM_6":null}})";
}

std::string FreshDir(const std::string& name) {
  const std::string dir = ::testing::TempDir() + "/interaction_curve_" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

void Write(const std::string& path, const std::string& text) {
  std::string error;
  ASSERT_TRUE(io::WriteFileAtomically(path, text, &error)) << error;
}

TEST(InteractionCurveTest, RecordsBecomeOneLinePerVariantInPassOrder) {
  const std::string dir = FreshDir("lines");
  Write(dir + "/baseline.p64000.json", Record("baseline", 64000, 1.5));
  Write(dir + "/baseline.p32000.json", Record("baseline", 32000, 2.0));
  Write(dir + "/no_a2a.p32000.json", Record("no_a2a", 32000, 1.9));
  Write(dir + "/summary.json", R"({"what":"not a record"})");
  std::vector<CurvePoint> points;
  std::string error;
  ASSERT_TRUE(ReadCurveRecords(dir, &points, &error)) << error;
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[0].val.count("CAM_6"), 0u);  // null metrics are left out
  const LinePlot plot = CurvePlot(points, "minFDE_6");
  ASSERT_EQ(plot.series.size(), 2u);
  EXPECT_EQ(plot.series[0].name, "baseline w64 seed 1");
  EXPECT_EQ(plot.series[0].x, (std::vector<double>{32000, 64000}));
  EXPECT_EQ(plot.series[0].y, (std::vector<double>{2.0, 1.5}));
  EXPECT_EQ(plot.series[1].name, "no_a2a w64 seed 1");
  EXPECT_EQ(CurveTable(points, "minFDE_6"),
            "| scene passes | baseline w64 seed 1 | no_a2a w64 seed 1 |\n|---|---|---|\n"
            "| 32000 | 2.000 | 1.900 |\n| 64000 | 1.500 | - |\n");
  EXPECT_TRUE(CurvePlot(points, "CAM_6").series.empty());
}

TEST(InteractionCurveTest, BadJsonIsNamedAndAnEmptyDirectoryRefused) {
  const std::string dir = FreshDir("bad");
  std::vector<CurvePoint> points;
  std::string error;
  EXPECT_FALSE(ReadCurveRecords(dir, &points, &error));
  EXPECT_NE(error.find("no curve records"), std::string::npos) << error;
  Write(dir + "/broken.json", "{\"variant\":");
  EXPECT_FALSE(ReadCurveRecords(dir, &points, &error));
  EXPECT_EQ(error, dir + "/broken.json: not valid JSON");
}

}  // namespace
}  // namespace ssli::study
