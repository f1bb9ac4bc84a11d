// Dataset cache: exact round trip, streaming build in input order, skip
// counting, and detection of truncated or corrupted files.
#include "io/dataset_cache.h"

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "io/argoverse_csv.h"
#include "io/atomic_file.h"
#include "io/cache_builder.h"

namespace ssli::io {
namespace {

namespace fs = std::filesystem;

std::string SampleDir() { return std::string(SSLI_TEST_DATA_DIR) + "/argoverse_sample/data"; }

// One directory per test: ctest runs tests of this file in parallel.
std::string TempDir(const std::string& name) {
  const std::string dir = testing::TempDir() + "/ssli_cache_" + name + "_" +
                          testing::UnitTest::GetInstance()->current_test_info()->name();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

CachedScene MakeScene(const std::string& name, int actors, int nodes) {
  CachedScene s;
  SceneTensors& t = s.tensors;
  t.name = name;
  t.city = "SUMO_GRID";
  t.frame = TargetFrame::FromOriginAndHeading({12.5, -3.25}, 0.75);
  for (int a = 0; a < actors; ++a) {
    t.track_id.push_back("track-" + std::to_string(a));
    t.agent_class.push_back(a % 2 ? AgentClass::kPedestrian : AgentClass::kCar);
    t.object_type.push_back(a == 0 ? ObjectType::kAgent : ObjectType::kOthers);
  }
  t.past = MatrixXfR::Random(actors, 60);
  t.ctrs = MatrixXfR::Random(actors, 2);
  t.future = MatrixXfR::Random(actors, 60);
  t.future_valid = MatrixXfR::Ones(actors, 30);
  t.graph.ctrs = MatrixXfR::Random(nodes, 2);
  t.graph.feats = MatrixXfR::Random(nodes, 2);
  t.graph.turn = MatrixXfR::Zero(nodes, 2);
  t.graph.control = MatrixXfR::Ones(nodes, 1);
  t.graph.intersect = MatrixXfR::Zero(nodes, 1);
  t.graph.lane_id.assign(nodes, 42);
  if (nodes > 1) {
    t.graph.pre[0].u = {1};
    t.graph.pre[0].v = {0};
    t.graph.left.u = {0};
    t.graph.left.v = {1};
  }
  s.sections[kSectionInteractionLabels] = std::string("labels\0bytes", 12);
  return s;
}

void ExpectSameScene(const CachedScene& a, const CachedScene& b) {
  const SceneTensors &x = a.tensors, &y = b.tensors;
  EXPECT_EQ(x.name, y.name);
  EXPECT_EQ(x.city, y.city);
  EXPECT_EQ(x.frame.origin, y.frame.origin);
  EXPECT_EQ(x.frame.heading, y.frame.heading);
  EXPECT_EQ(x.track_id, y.track_id);
  EXPECT_EQ(x.agent_class, y.agent_class);
  EXPECT_EQ(x.object_type, y.object_type);
  EXPECT_EQ(x.past, y.past);
  EXPECT_EQ(x.ctrs, y.ctrs);
  EXPECT_EQ(x.future, y.future);
  EXPECT_EQ(x.future_valid, y.future_valid);
  EXPECT_EQ(x.graph.ctrs, y.graph.ctrs);
  EXPECT_EQ(x.graph.feats, y.graph.feats);
  EXPECT_EQ(x.graph.control, y.graph.control);
  EXPECT_EQ(x.graph.lane_id, y.graph.lane_id);
  for (int d = 0; d < kNumDilations; ++d) {
    EXPECT_EQ(x.graph.pre[d], y.graph.pre[d]);
    EXPECT_EQ(x.graph.suc[d], y.graph.suc[d]);
  }
  EXPECT_EQ(x.graph.left, y.graph.left);
  EXPECT_EQ(x.graph.right, y.graph.right);
  EXPECT_EQ(a.sections, b.sections);
}

TEST(DatasetCacheTest, RoundTripIsExact) {
  const std::string path = TempDir("roundtrip") + "/x.cache";
  std::vector<CachedScene> scenes = {MakeScene("a", 5, 7), MakeScene("empty-map", 1, 0),
                                     MakeScene("c", 30, 200)};
  DatasetCacheWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(path, "{\"frame\":\"robust\"}", &error)) << error;
  EXPECT_FALSE(fs::exists(path));  // nothing visible until Finish
  for (const auto& s : scenes) ASSERT_TRUE(writer.Append(s, &error)) << error;
  ASSERT_TRUE(writer.Finish(&error)) << error;
  DatasetCacheReader reader;
  ASSERT_TRUE(reader.Open(path, &error)) << error;
  EXPECT_EQ(reader.metadata(), "{\"frame\":\"robust\"}");
  ASSERT_EQ(reader.size(), 3);
  for (int i = 2; i >= 0; --i) {  // random access
    CachedScene back;
    ASSERT_TRUE(reader.Read(i, &back, &error)) << error;
    ExpectSameScene(scenes[i], back);
  }
}

// A record's sections come in ascending tag order, each once (the writer's
// std::map order); a payload that repeats or reorders tags would decode to a
// scene that encodes to other bytes, so it is refused.
TEST(DatasetCacheTest, RepeatedOrReorderedSectionTagsAreRefused) {
  CachedScene scene = MakeScene("a", 2, 3);
  scene.sections.clear();
  scene.sections[7] = "x";
  scene.sections[9] = "y";
  std::string bytes;
  EncodeCachedScene(scene, &bytes);
  CachedScene back;
  std::string error;
  ASSERT_TRUE(DecodeCachedScene(bytes, &back, &error)) << error;
  // The two sections are the payload's last 2 x (4 + 8 + 1) bytes: tag, length, one byte.
  const size_t second_tag = bytes.size() - 13, first_tag = bytes.size() - 26;
  ASSERT_EQ(static_cast<uint8_t>(bytes[first_tag]), 7);
  ASSERT_EQ(static_cast<uint8_t>(bytes[second_tag]), 9);
  std::string repeated = bytes;
  repeated[second_tag] = 7;
  EXPECT_FALSE(DecodeCachedScene(repeated, &back, &error));
  EXPECT_EQ(error, "cached scene: section tags repeated or out of order");
  std::string reordered = bytes;
  reordered[first_tag] = 9;
  reordered[second_tag] = 7;
  EXPECT_FALSE(DecodeCachedScene(reordered, &back, &error));
  EXPECT_EQ(error, "cached scene: section tags repeated or out of order");
}

TEST(DatasetCacheTest, CacheWithoutRecordsOpensEmpty) {
  // No records: an empty offset table, read without touching its data
  // (a null pointer; the sanitizer build checks that).
  const std::string path = TempDir("no_records") + "/x.cache";
  DatasetCacheWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(path, "{}", &error)) << error;
  ASSERT_TRUE(writer.Finish(&error)) << error;
  DatasetCacheReader reader;
  ASSERT_TRUE(reader.Open(path, &error)) << error;
  EXPECT_EQ(reader.size(), 0);
  EXPECT_EQ(reader.metadata(), "{}");
}

TEST(DatasetCacheTest, UnfinishedWriterLeavesOldFileIntact) {
  const std::string path = TempDir("atomic") + "/x.cache";
  std::string write_error;
  ASSERT_TRUE(WriteFileAtomically(path, "previous", &write_error)) << write_error;
  {
    DatasetCacheWriter writer;
    std::string error;
    ASSERT_TRUE(writer.Open(path, "{}", &error));
    ASSERT_TRUE(writer.Append(MakeScene("a", 2, 2), &error));
    // destroyed without Finish: simulated crash / error
  }
  std::string contents, error;
  ASSERT_TRUE(ReadFileToString(path, &contents, &error));
  EXPECT_EQ(contents, "previous");
  EXPECT_EQ(
      std::distance(fs::directory_iterator(fs::path(path).parent_path()), fs::directory_iterator()),
      1);  // the temporary file is gone
}

class CorruptCacheTest : public testing::Test {
 protected:
  void SetUp() override {
    path_ = TempDir("corrupt") + "/x.cache";
    DatasetCacheWriter writer;
    std::string error;
    ASSERT_TRUE(writer.Open(path_, "{}", &error));
    for (int i = 0; i < 4; ++i)
      ASSERT_TRUE(writer.Append(MakeScene("s" + std::to_string(i), 6, 9), &error));
    ASSERT_TRUE(writer.Finish(&error));
    ASSERT_TRUE(ReadFileToString(path_, &bytes_, &error));
  }
  void Rewrite(const std::string& bytes) {
    std::ofstream(path_, std::ios::binary | std::ios::trunc) << bytes;
  }
  std::string path_, bytes_;
};

TEST_F(CorruptCacheTest, TruncatedFileIsDetected) {
  for (size_t keep : {bytes_.size() - 1, bytes_.size() / 2, size_t{10}, size_t{0}}) {
    Rewrite(bytes_.substr(0, keep));
    DatasetCacheReader reader;
    std::string error;
    EXPECT_FALSE(reader.Open(path_, &error)) << keep;
    EXPECT_NE(error.find(path_), std::string::npos) << error;
  }
}

TEST_F(CorruptCacheTest, FlippedPayloadByteFailsChecksum) {
  std::string bad = bytes_;
  bad[bad.size() / 2] ^= 0x5a;  // inside some record's payload
  Rewrite(bad);
  DatasetCacheReader reader;
  std::string error;
  ASSERT_TRUE(reader.Open(path_, &error)) << error;  // footer is intact
  int failures = 0;
  for (int i = 0; i < reader.size(); ++i) {
    CachedScene s;
    if (!reader.Read(i, &s, &error)) {
      ++failures;
      EXPECT_NE(error.find("record " + std::to_string(i)), std::string::npos) << error;
    }
  }
  EXPECT_EQ(failures, 1);
}

TEST_F(CorruptCacheTest, FlippedFooterByteIsDetected) {
  std::string bad = bytes_;
  bad[bad.size() - 30] ^= 0x01;  // in the offset table
  Rewrite(bad);
  DatasetCacheReader reader;
  std::string error;
  EXPECT_FALSE(reader.Open(path_, &error));
  EXPECT_NE(error.find("corrupted"), std::string::npos) << error;
}

TEST_F(CorruptCacheTest, OtherFileAndOtherVersionAreRejected) {
  Rewrite("TIMESTAMP,TRACK_ID,OBJECT_TYPE,X,Y,CITY_NAME\n" + std::string(100, 'x'));
  DatasetCacheReader reader;
  std::string error;
  EXPECT_FALSE(reader.Open(path_, &error));
  EXPECT_NE(error.find("bad magic"), std::string::npos) << error;
  std::string other = bytes_;
  other[8] = 99;  // version field
  Rewrite(other);
  DatasetCacheReader reader2;
  EXPECT_FALSE(reader2.Open(path_, &error));
  EXPECT_NE(error.find("version 99"), std::string::npos) << error;
}

TEST(CacheBuilderTest, BuildsRealFilesInOrderAndCountsSkips) {
  const std::string dir = TempDir("build");
  // Five real scenes plus two bad ones: a 2-timestamp fixture and garbage.
  for (const auto& entry : fs::directory_iterator(SampleDir()))
    fs::copy_file(entry.path(), dir + "/" + entry.path().filename().string());
  fs::copy_file(std::string(SSLI_TEST_DATA_DIR) + "/argoverse_sample/api_fixture_0.csv",
                dir + "/0000_two_steps.csv");
  std::ofstream(dir + "/9999_garbage.csv") << "not,a,scene\n";
  std::string error;
  for (int jobs : {1, 2}) {
    CacheBuildOptions options;
    options.inputs = ListSceneFiles(dir, &error);
    ASSERT_EQ(options.inputs.size(), 7u);
    options.output_path = dir + "/out" + std::to_string(jobs) + ".cache";
    options.jobs = jobs;
    options.show_progress = false;
    CacheBuildSummary summary;
    ASSERT_TRUE(BuildDatasetCache(options, &summary, &error)) << error;
    EXPECT_EQ(summary.scenes_read, 7);
    EXPECT_EQ(summary.scenes_written, 5);
    EXPECT_EQ(summary.skipped["wrong_step_count"], 1);
    EXPECT_EQ(summary.scenes_skipped(), 2);
    ASSERT_EQ(summary.errors.size(), 2u);
    EXPECT_NE(summary.errors[0].find("0000_two_steps.csv"), std::string::npos);
    EXPECT_EQ(summary.map_free_scenes, 5);
    DatasetCacheReader reader;
    ASSERT_TRUE(reader.Open(options.output_path, &error)) << error;
    ASSERT_EQ(reader.size(), 5);
    const char* order[] = {"2645", "3700", "3828", "3861", "4791"};
    for (int i = 0; i < 5; ++i) {
      CachedScene s;
      ASSERT_TRUE(reader.Read(i, &s, &error)) << error;
      EXPECT_EQ(s.tensors.name, order[i]);
    }
  }
  // Deterministic: the 1-thread and 2-thread caches are byte-identical.
  std::string a, b;
  ASSERT_TRUE(ReadFileToString(dir + "/out1.cache", &a, &error));
  ASSERT_TRUE(ReadFileToString(dir + "/out2.cache", &b, &error));
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace ssli::io
