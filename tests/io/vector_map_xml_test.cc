// Argoverse v1 vector-map XML reader and writer (SPEC §1). Error tests edit
// one line of a valid file whose line numbers are known by construction and
// check the message names the file, that line and the problem.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "io/vector_map.h"

namespace ssli::io {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;
using ::testing::IsEmpty;
using ::testing::StartsWith;

// A fresh, empty directory for the current test (call once per test).
std::string TestDir() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir()) /
                                    ("ssli_vector_map_xml_" + std::to_string(::getpid())) /
                                    info->name();
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

std::string WriteText(const std::string& name, const std::string& text) {
  const std::string path = TestDir() + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  return out.str();
}

// A valid two-lane file in Argoverse layout; element k of the vector is line
// k + 1. Lane 100 runs (0,0)->(10,0) into lane 200 (10,0)->(20,0.5).
std::vector<std::string> BaseLines() {
  return {
      R"(<ArgoverseVectorMap>)",                           // 1
      R"(  <node id="1" x="0" y="0" />)",                  // 2
      R"(  <node id="2" x="10" y="0" />)",                 // 3
      R"(  <node id="3" x="20" y="0.5" height="1.5" />)",  // 4
      R"(  <way lane_id="100">)",                          // 5
      R"(    <tag k="has_traffic_control" v="False" />)",  // 6
      R"(    <tag k="turn_direction" v="NONE" />)",        // 7
      R"(    <tag k="is_intersection" v="False" />)",      // 8
      R"(    <tag k="l_neighbor_id" v="None" />)",         // 9
      R"(    <tag k="r_neighbor_id" v="None" />)",         // 10
      R"(    <nd ref="1" />)",                             // 11
      R"(    <nd ref="2" />)",                             // 12
      R"(    <tag k="successor" v="200" />)",              // 13
      R"(  </way>)",                                       // 14
      R"(  <way lane_id="200">)",                          // 15
      R"(    <tag k="has_traffic_control" v="True" />)",   // 16
      R"(    <tag k="turn_direction" v="LEFT" />)",        // 17
      R"(    <tag k="is_intersection" v="True" />)",       // 18
      R"(    <tag k="l_neighbor_id" v="None" />)",         // 19
      R"(    <tag k="r_neighbor_id" v="None" />)",         // 20
      R"(    <nd ref="2" />)",                             // 21
      R"(    <nd ref="3" />)",                             // 22
      R"(    <tag k="predecessor" v="100" />)",            // 23
      R"(  </way>)",                                       // 24
      R"(</ArgoverseVectorMap>)",                          // 25
  };
}

std::string Join(const std::vector<std::string>& lines) {
  std::string text;
  for (const std::string& line : lines) text += line + "\n";
  return text;
}

// BaseLines() with line `line` (1-based) replaced by `replacement`.
std::string BaseWithLine(int line, const std::string& replacement) {
  std::vector<std::string> lines = BaseLines();
  lines.at(line - 1) = replacement;
  return Join(lines);
}

// Reads `text` from a file and expects failure "<path>:<line>: ...problem...".
void ExpectReadError(const std::string& text, int line, const std::string& problem) {
  const std::string path = WriteText("bad_map.xml", text);
  VectorMap map;
  std::string error;
  EXPECT_FALSE(ReadVectorMapXml(path, &map, &error));
  EXPECT_THAT(error, StartsWith(path + ":" + std::to_string(line) + ": ")) << error;
  EXPECT_THAT(error, HasSubstr(problem)) << error;
  EXPECT_EQ(map.NumLanes(), 0);
}

TEST(VectorMapXmlTest, ReadsArgoverseLayout) {
  const std::string path = WriteText("map.xml", Join(BaseLines()));
  VectorMap map;
  std::string error;
  ASSERT_TRUE(ReadVectorMapXml(path, &map, &error)) << error;
  ASSERT_EQ(map.NumLanes(), 2);
  const Lane& a = map.lane(0);
  EXPECT_EQ(a.id, 100);
  EXPECT_THAT(a.centerline, ElementsAre(Eigen::Vector2d(0, 0), Eigen::Vector2d(10, 0)));
  EXPECT_FALSE(a.has_traffic_control);
  EXPECT_EQ(a.turn_direction, TurnDirection::kNone);
  EXPECT_FALSE(a.is_intersection);
  EXPECT_FALSE(a.l_neighbor_id.has_value());
  EXPECT_FALSE(a.r_neighbor_id.has_value());
  EXPECT_THAT(a.predecessors, IsEmpty());
  EXPECT_THAT(a.successors, ElementsAre(200));
  const Lane& b = map.lane(1);
  EXPECT_EQ(b.id, 200);
  EXPECT_THAT(b.centerline, ElementsAre(Eigen::Vector2d(10, 0), Eigen::Vector2d(20, 0.5)));
  EXPECT_TRUE(b.has_traffic_control);
  EXPECT_EQ(b.turn_direction, TurnDirection::kLeft);
  EXPECT_TRUE(b.is_intersection);
  EXPECT_THAT(b.predecessors, ElementsAre(100));
  EXPECT_THAT(b.successors, IsEmpty());
  EXPECT_EQ(map.city, "");
}

TEST(VectorMapXmlTest, ReadsTagsInAnyOrderAndNeighbourIds) {
  // nd before tags, tags between nds, nodes after the ways that use them.
  const std::string text = R"(<ArgoverseVectorMap>
  <way lane_id="-5">
    <nd ref="7" />
    <tag k="r_neighbor_id" v="9223372036854775807" />
    <tag k="successor" v="-5" />
    <tag k="turn_direction" v="RIGHT" />
    <nd ref="8" />
    <tag k="l_neighbor_id" v="-5" />
    <tag k="predecessor" v="9223372036854775807" />
    <tag k="is_intersection" v="False" />
    <tag k="predecessor" v="-5" />
    <tag k="has_traffic_control" v="True" />
    <nd ref="7" />
  </way>
  <way lane_id="9223372036854775807">
    <tag k="has_traffic_control" v="False" /><tag k="turn_direction" v="NONE" />
    <tag k="is_intersection" v="True" /><tag k="l_neighbor_id" v="None" />
    <tag k="r_neighbor_id" v="None" /><nd ref="8" /><nd ref="7" />
  </way>
  <node id="7" x="-1.25e3" y="3.5" height="-2" />
  <node id="8" x="0.1" y="1e-3" />
</ArgoverseVectorMap>
)";
  const std::string path = WriteText("pruned_argoverse_MIA_10316_vector_map.xml", text);
  VectorMap map;
  std::string error;
  ASSERT_TRUE(ReadVectorMapXml(path, &map, &error)) << error;
  ASSERT_EQ(map.NumLanes(), 2);
  const Lane& a = map.lane(0);
  EXPECT_EQ(a.id, -5);
  EXPECT_THAT(a.centerline, ElementsAre(Eigen::Vector2d(-1250, 3.5), Eigen::Vector2d(0.1, 0.001),
                                        Eigen::Vector2d(-1250, 3.5)));
  EXPECT_TRUE(a.has_traffic_control);
  EXPECT_EQ(a.turn_direction, TurnDirection::kRight);
  EXPECT_EQ(a.l_neighbor_id, std::optional<int64_t>(-5));
  EXPECT_EQ(a.r_neighbor_id, std::optional<int64_t>(INT64_MAX));
  EXPECT_THAT(a.predecessors, ElementsAre(INT64_MAX, -5));
  EXPECT_THAT(a.successors, ElementsAre(-5));
  EXPECT_EQ(map.lane(1).id, INT64_MAX);
  EXPECT_TRUE(map.lane(1).is_intersection);
  EXPECT_EQ(map.city, "MIA");  // from the Argoverse file name
}

// Every attribute kind, ids at the int64 limits, coordinates that need all
// 17 significant digits, a subnormal and a signed zero.
VectorMap EveryAttributeMap() {
  VectorMap map;
  map.city = "PIT & \"friends\" <test>";
  Lane a;
  a.id = INT64_MIN;
  // 1e7: kMaxAbsCoordinate, the largest coordinate the reader accepts.
  a.centerline = {{0.1 + 0.2, 1.0 / 3.0}, {-123456.78901234567, 5e-324}, {1e7, -0.0}};
  a.has_traffic_control = true;
  a.turn_direction = TurnDirection::kLeft;
  a.is_intersection = true;
  a.l_neighbor_id = INT64_MAX;
  a.successors = {INT64_MAX, 42, 42};
  Lane b;
  b.id = INT64_MAX;
  b.centerline = {{2.0, 3.0}, {std::nextafter(2.0, 3.0), 3.0}};
  b.turn_direction = TurnDirection::kRight;
  b.r_neighbor_id = INT64_MIN;
  b.predecessors = {INT64_MIN, 42};
  Lane c;
  c.id = 42;
  c.centerline = {{-7.5, 8.25}, {-7.5, 9.25}, {-8.5, 9.25}, {-8.5, 10}};
  c.l_neighbor_id = 42;
  c.r_neighbor_id = INT64_MAX;
  c.predecessors = {INT64_MAX, INT64_MIN};
  c.successors = {INT64_MIN};
  map.AddLane(a);
  map.AddLane(b);
  map.AddLane(c);
  return map;
}

TEST(VectorMapXmlTest, RoundTripIsExact) {
  const VectorMap original = EveryAttributeMap();
  const std::string dir = TestDir();
  const std::string path = dir + "/round_trip.xml";
  std::string error;
  ASSERT_TRUE(WriteVectorMapXml(original, path, &error)) << error;
  VectorMap read;
  ASSERT_TRUE(ReadVectorMapXml(path, &read, &error)) << error;
  EXPECT_EQ(read, original);
  EXPECT_EQ(read.city, original.city);
  // Bitwise, not just ==: the signed zero and the subnormal survive.
  EXPECT_TRUE(std::signbit(read.lane(0).centerline[2].y()));
  EXPECT_EQ(read.lane(0).centerline[1].y(), std::numeric_limits<double>::denorm_min());
  EXPECT_EQ(read.lane(0).centerline[0].x(), 0.1 + 0.2);
  EXPECT_NE(read.lane(0).centerline[0].x(), 0.3);
  // Writing what was read reproduces the same bytes.
  const std::string again = dir + "/again.xml";
  ASSERT_TRUE(WriteVectorMapXml(read, again, &error)) << error;
  EXPECT_EQ(ReadText(again), ReadText(path));
}

TEST(VectorMapXmlTest, WriterNumbersNodesSequentiallyInLaneOrder) {
  VectorMap map;
  Lane a;
  a.id = 5;
  a.centerline = {{1, 2}, {3.5, -4}};
  a.successors = {6};
  Lane b;
  b.id = 6;
  b.centerline = {{3.5, -4}, {0.1, 0}, {7, 8}};
  b.predecessors = {5};
  map.AddLane(a);
  map.AddLane(b);
  const std::string path = TestDir() + "/nodes.xml";
  std::string error;
  ASSERT_TRUE(WriteVectorMapXml(map, path, &error)) << error;
  const std::string expected = R"(<ArgoverseVectorMap>
  <node id="0" x="1" y="2" />
  <node id="1" x="3.5" y="-4" />
  <node id="2" x="3.5" y="-4" />
  <node id="3" x="0.1" y="0" />
  <node id="4" x="7" y="8" />
  <way lane_id="5">
    <tag k="has_traffic_control" v="False" />
    <tag k="turn_direction" v="NONE" />
    <tag k="is_intersection" v="False" />
    <tag k="l_neighbor_id" v="None" />
    <tag k="r_neighbor_id" v="None" />
    <nd ref="0" />
    <nd ref="1" />
    <tag k="successor" v="6" />
  </way>
  <way lane_id="6">
    <tag k="has_traffic_control" v="False" />
    <tag k="turn_direction" v="NONE" />
    <tag k="is_intersection" v="False" />
    <tag k="l_neighbor_id" v="None" />
    <tag k="r_neighbor_id" v="None" />
    <nd ref="2" />
    <nd ref="3" />
    <nd ref="4" />
    <tag k="predecessor" v="5" />
  </way>
</ArgoverseVectorMap>
)";
  EXPECT_EQ(ReadText(path), expected);
}

TEST(VectorMapXmlTest, WriteReplacesAtomicallyAndReportsFailure) {
  const std::string dir = TestDir();
  const std::string path = dir + "/map.xml";
  std::ofstream(path) << "old contents";
  std::string error;
  ASSERT_TRUE(WriteVectorMapXml(EveryAttributeMap(), path, &error)) << error;
  EXPECT_FALSE(std::filesystem::exists(TemporaryPathFor(path)));
  EXPECT_THAT(ReadText(path), StartsWith("<ArgoverseVectorMap"));
  // Only map.xml remains in the directory.
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1);

  const std::string missing = dir + "/no_such_dir/map.xml";
  EXPECT_FALSE(WriteVectorMapXml(EveryAttributeMap(), missing, &error));
  EXPECT_THAT(error, StartsWith(missing + ": "));
}

TEST(VectorMapXmlTest, WriterRefusesDanglingLaneReference) {
  VectorMap map;
  Lane a;
  a.id = 1;
  a.centerline = {{0, 0}, {1, 0}};
  a.r_neighbor_id = 77;
  map.AddLane(a);
  const std::string path = TestDir() + "/dangling.xml";
  std::string error;
  EXPECT_FALSE(WriteVectorMapXml(map, path, &error));
  EXPECT_EQ(error, path + ": lane 1: r_neighbor_id 77 names no lane in the map");
  EXPECT_FALSE(std::filesystem::exists(path));
}

TEST(VectorMapXmlTest, FailedReadLeavesMapUntouched) {
  VectorMap map = EveryAttributeMap();
  const VectorMap before = map;
  const std::string path = WriteText("bad.xml", BaseWithLine(12, R"(    <nd ref="99" />)"));
  std::string error;
  EXPECT_FALSE(ReadVectorMapXml(path, &map, &error));
  EXPECT_EQ(map, before);
  EXPECT_EQ(map.city, before.city);
}

// --- one test per reader error ---

TEST(VectorMapXmlErrorTest, UnreadableFile) {
  const std::string path = TestDir() + "/does_not_exist.xml";
  VectorMap map;
  std::string error;
  EXPECT_FALSE(ReadVectorMapXml(path, &map, &error));
  EXPECT_THAT(error, StartsWith(path + ": cannot open"));
  EXPECT_THAT(error, HasSubstr("No such file"));
}

TEST(VectorMapXmlErrorTest, DirectoryIsNotAFile) {
  const std::string path = TestDir();
  VectorMap map;
  std::string error;
  EXPECT_FALSE(ReadVectorMapXml(path, &map, &error));
  EXPECT_EQ(error, path + ": cannot open: is a directory");
}

TEST(VectorMapXmlErrorTest, NotWellFormedXml) {
  ExpectReadError(BaseWithLine(14, "  </wya>"), 14, "not well-formed XML");
}

TEST(VectorMapXmlErrorTest, EmptyFile) {
  ExpectReadError("", 1, "not well-formed XML: No document element found");
}

TEST(VectorMapXmlErrorTest, WrongRootElement) {
  std::vector<std::string> lines = BaseLines();
  lines.front() = "<osm>";
  lines.back() = "</osm>";
  ExpectReadError(Join(lines), 1, "root element is <osm>, expected <ArgoverseVectorMap>");
}

TEST(VectorMapXmlErrorTest, DanglingNodeReference) {
  ExpectReadError(BaseWithLine(21, R"(    <nd ref="4" />)"), 21,
                  "lane 200: nd ref=4 names no <node> (dangling node reference)");
}

TEST(VectorMapXmlErrorTest, DanglingSuccessor) {
  ExpectReadError(BaseWithLine(13, R"(    <tag k="successor" v="201" />)"), 13,
                  "lane 100: successor 201 names no lane in this map (dangling lane reference)");
}

TEST(VectorMapXmlErrorTest, DanglingPredecessor) {
  ExpectReadError(BaseWithLine(23, R"(    <tag k="predecessor" v="-100" />)"), 23,
                  "lane 200: predecessor -100 names no lane in this map (dangling lane reference)");
}

TEST(VectorMapXmlErrorTest, DanglingNeighbour) {
  ExpectReadError(
      BaseWithLine(20, R"(    <tag k="r_neighbor_id" v="300" />)"), 20,
      "lane 200: r_neighbor_id 300 names no lane in this map (dangling lane reference)");
}

TEST(VectorMapXmlErrorTest, LaneWithOnePoint) {
  ExpectReadError(BaseWithLine(22, ""), 15,
                  "lane 200 has 1 centerline point(s); a lane needs at least 2");
}

TEST(VectorMapXmlErrorTest, NonNumericCoordinate) {
  ExpectReadError(BaseWithLine(3, R"(  <node id="2" x="10m" y="0" />)"), 3,
                  R"(<node> attribute x="10m" is not a finite number)");
}

TEST(VectorMapXmlErrorTest, NonFiniteCoordinate) {
  ExpectReadError(BaseWithLine(4, R"(  <node id="3" x="20" y="inf" />)"), 4,
                  R"(<node> attribute y="inf" is not a finite number)");
}

TEST(VectorMapXmlErrorTest, NonNumericHeight) {
  ExpectReadError(BaseWithLine(4, R"(  <node id="3" x="20" y="0.5" height="" />)"), 4,
                  R"(<node> attribute height="" is not a finite number)");
}

TEST(VectorMapXmlErrorTest, MissingCoordinate) {
  ExpectReadError(BaseWithLine(2, R"(  <node id="1" x="0" />)"), 2,
                  "<node> is missing attribute y");
}

TEST(VectorMapXmlErrorTest, NonNumericNodeId) {
  ExpectReadError(BaseWithLine(2, R"(  <node id="a1" x="0" y="0" />)"), 2,
                  R"(<node> attribute id="a1" is not a 64-bit integer)");
}

TEST(VectorMapXmlErrorTest, LaneIdOutOfRange) {
  ExpectReadError(BaseWithLine(15, R"(  <way lane_id="9223372036854775808">)"), 15,
                  R"(<way> attribute lane_id="9223372036854775808" is not a 64-bit integer)");
}

TEST(VectorMapXmlErrorTest, NonNumericNdRef) {
  ExpectReadError(BaseWithLine(11, R"(    <nd ref="1.0" />)"), 11,
                  R"(<nd> attribute ref="1.0" is not a 64-bit integer)");
}

TEST(VectorMapXmlErrorTest, NonNumericSuccessor) {
  ExpectReadError(BaseWithLine(13, R"(    <tag k="successor" v="None" />)"), 13,
                  R"(lane 100: successor v="None" is not a 64-bit integer lane id)");
}

TEST(VectorMapXmlErrorTest, BadNeighbourValue) {
  ExpectReadError(
      BaseWithLine(9, R"(    <tag k="l_neighbor_id" v="none" />)"), 9,
      R"(lane 100: tag l_neighbor_id v="none" is not a 64-bit integer lane id or None)");
}

TEST(VectorMapXmlErrorTest, BadTrueFalse) {
  ExpectReadError(BaseWithLine(18, R"(    <tag k="is_intersection" v="true" />)"), 18,
                  R"(lane 200: tag is_intersection v="true" is not True or False)");
}

TEST(VectorMapXmlErrorTest, BadTurnDirection) {
  ExpectReadError(BaseWithLine(7, R"(    <tag k="turn_direction" v="STRAIGHT" />)"), 7,
                  R"(lane 100: tag turn_direction v="STRAIGHT" is not LEFT, RIGHT or NONE)");
}

TEST(VectorMapXmlErrorTest, DuplicateNodeId) {
  ExpectReadError(BaseWithLine(4, R"(  <node id="1" x="20" y="0.5" />)"), 4,
                  "duplicate node id 1 (first defined at line 2)");
}

TEST(VectorMapXmlErrorTest, DuplicateLaneId) {
  ExpectReadError(BaseWithLine(15, R"(  <way lane_id="100">)"), 15,
                  "duplicate lane_id 100 (first defined at line 5)");
}

TEST(VectorMapXmlErrorTest, DuplicateSingleValuedTag) {
  ExpectReadError(BaseWithLine(19, R"(    <tag k="r_neighbor_id" v="None" />)"), 20,
                  "lane 200: tag r_neighbor_id given twice (first at line 19)");
}

TEST(VectorMapXmlErrorTest, MissingTag) {
  ExpectReadError(BaseWithLine(8, ""), 5, R"(lane 100: missing tag k="is_intersection")");
}

TEST(VectorMapXmlErrorTest, UnknownTagKey) {
  ExpectReadError(BaseWithLine(13, R"(    <tag k="sucessor" v="200" />)"), 13,
                  R"(lane 100: unknown tag k="sucessor")");
}

TEST(VectorMapXmlErrorTest, UnexpectedElement) {
  ExpectReadError(BaseWithLine(12, R"(    <node id="9" x="1" y="1" />)"), 12,
                  "lane 100: unexpected element <node>");
}

TEST(VectorMapXmlErrorTest, UnexpectedText) {
  ExpectReadError(BaseWithLine(14, "  </way> stray"), 14,
                  "unexpected text in <ArgoverseVectorMap>");
}

}  // namespace
}  // namespace ssli::io
