// Tests of io/'s defences against hostile input files and concurrent
// writers: non-regular and oversized files, out-of-range coordinates,
// file names that later writers would refuse, escaped and capped echoes of
// input text, the output lock, stale temporaries of dead processes, the
// cache's metadata checksum and content digest, and a cache build in which
// every scene is skipped. Expected values are stated by the contracts in
// io/regular_file.h, io/echo_text.h, io/output_lock.h and io/atomic_file.h.
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "io/argoverse_csv.h"
#include "io/atomic_file.h"
#include "io/byte_stream.h"
#include "io/cache_builder.h"
#include "io/dataset_cache.h"
#include "io/echo_text.h"
#include "io/output_files.h"
#include "io/output_lock.h"
#include "io/regular_file.h"
#include "io/vector_map.h"
#include "tests/io/file_text.h"

namespace ssli::io {
namespace {

namespace fs = std::filesystem;

const std::string kSample = std::string(SSLI_TEST_DATA_DIR) + "/argoverse_sample/data/3861.csv";

std::string FreshDir() {
  const testing::TestInfo* info = testing::UnitTest::GetInstance()->current_test_info();
  const fs::path dir =
      fs::path(testing::TempDir()) /
      ("ssli_hostile_" + std::string(info->test_suite_name()) + "_" + info->name());
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

using testing_io::Slurp;
using testing_io::Spit;

// The sample with line `line` (1-based) given `value` in column `column`.
std::string SampleWithField(int line, int column, const std::string& value) {
  std::istringstream in(Slurp(kSample));
  std::string out, row;
  for (int n = 1; std::getline(in, row); ++n) {
    if (n == line) {
      std::vector<std::string> fields;
      std::istringstream cells(row);
      for (std::string f; std::getline(cells, f, ',');) fields.push_back(f);
      fields.at(column) = value;
      row.clear();
      for (size_t i = 0; i < fields.size(); ++i) row += (i ? "," : "") + fields[i];
    }
    out += row + "\n";
  }
  return out;
}

TEST(RegularFileTest, FifoIsRefusedWithoutBlocking) {
  const std::string path = FreshDir() + "/x.csv";
  ASSERT_EQ(::mkfifo(path.c_str(), 0644), 0);
  std::string text = "unchanged", error;
  // No writer ever opens the FIFO: a blocking open would hang the test.
  EXPECT_EQ(ReadRegularFile(path, 1 << 20, &text, &error), FileReadStatus::kNotRegularFile);
  EXPECT_EQ(error, path + ": is a FIFO, not a regular file");
  EXPECT_EQ(text, "unchanged");
}

TEST(RegularFileTest, SymlinkToDeviceIsRefused) {
  const std::string path = FreshDir() + "/z.csv";
  fs::create_symlink("/dev/zero", path);
  std::string text, error;
  EXPECT_EQ(ReadRegularFile(path, 1 << 20, &text, &error), FileReadStatus::kNotRegularFile);
  EXPECT_EQ(error, path + ": is a character device, not a regular file");
}

TEST(RegularFileTest, SparseFileOverTheLimitIsRefusedBeforeReading) {
  const std::string path = FreshDir() + "/big.csv";
  { std::ofstream out(path); }
  // 3 GiB of holes: allocating it would exhaust memory on a small machine.
  fs::resize_file(path, uint64_t{3} << 30);
  std::string text, error;
  EXPECT_EQ(ReadRegularFile(path, kMaxSceneCsvBytes, &text, &error), FileReadStatus::kTooLarge);
  EXPECT_EQ(error, path + ": 3221225472 bytes, over the 16 MiB limit for this file");
  EXPECT_TRUE(text.empty());
}

TEST(RegularFileTest, FileAtTheLimitIsRead) {
  const std::string path = FreshDir() + "/exact";
  Spit(path, std::string(1000, 'a'));
  std::string text, error;
  EXPECT_EQ(ReadRegularFile(path, 1000, &text, &error), FileReadStatus::kOk) << error;
  EXPECT_EQ(text.size(), 1000u);
  EXPECT_EQ(ReadRegularFile(path, 999, &text, &error), FileReadStatus::kTooLarge);
  EXPECT_EQ(error, path + ": 1000 bytes, over the 999 bytes limit for this file");
}

TEST(RegularFileTest, LimitsAreStatedInBinaryUnits) {
  EXPECT_EQ(ByteLimitText(uint64_t{16} << 20), "16 MiB");
  EXPECT_EQ(ByteLimitText(uint64_t{4} << 30), "4 GiB");
  EXPECT_EQ(ByteLimitText(1536), "1536 bytes");
}

TEST(EchoTextTest, ControlBytesAreEscapedAndLongTextIsCut) {
  EXPECT_EQ(QuotedExcerpt("CAR"), "'CAR'");
  EXPECT_EQ(QuotedExcerpt("A\x1b[2J\n"), "'A\\x1b[2J\\x0a'");
  EXPECT_EQ(QuotedExcerpt("it's \\"), "'it\\'s \\\\'");
  EXPECT_EQ(QuotedExcerpt("\xc3\xa9"), "'\\xc3\\xa9'");
  EXPECT_EQ(QuotedExcerpt(std::string(20000000, 'x')),
            "'" + std::string(kMaxEchoBytes, 'x') + "'... (20000000 bytes)");
  EXPECT_EQ(EscapedExcerpt("abcdef", 3), "abc... (6 bytes)");
}

class HostileCsvTest : public testing::Test {
 protected:
  void SetUp() override { dir_ = FreshDir(); }
  // Reads `name` written with `text`; returns the skip reason.
  CsvSkipReason Read(const std::string& name, const std::string& text) {
    path_ = dir_ + "/" + name;
    Spit(path_, text);
    Scene scene;
    CsvSkipReason reason = CsvSkipReason::kNone;
    EXPECT_FALSE(ReadArgoverseCsv(path_, &scene, &error_, &reason));
    return reason;
  }
  std::string dir_, path_, error_;
};

TEST_F(HostileCsvTest, HugeFiniteCoordinatesAreRejectedWithTheRange) {
  // Line 5 is the first AGENT row of 3861.csv; column 3 is X, 4 is Y.
  EXPECT_EQ(Read("x.csv", SampleWithField(5, 3, "1e39")), CsvSkipReason::kCoordinateOutOfRange);
  EXPECT_EQ(error_, path_ + ":5: X '1e39' is outside the accepted range [-1e+07, 1e+07] m");
  EXPECT_EQ(Read("y.csv", SampleWithField(7, 4, "-1e300")), CsvSkipReason::kCoordinateOutOfRange);
  EXPECT_EQ(error_, path_ + ":7: Y '-1e300' is outside the accepted range [-1e+07, 1e+07] m");
  // The bound itself is accepted.
  Spit(dir_ + "/edge.csv", SampleWithField(5, 3, "10000000"));
  Scene scene;
  std::string error;
  EXPECT_TRUE(ReadArgoverseCsv(dir_ + "/edge.csv", &scene, &error)) << error;
}

TEST_F(HostileCsvTest, SceneNameWithCommaIsRejectedAtReadTime) {
  EXPECT_EQ(Read("a,b.csv", Slurp(kSample)), CsvSkipReason::kBadFileName);
  EXPECT_EQ(error_, path_ + ": scene name 'a,b' (the file stem) is empty or has ',', CR or LF");
}

TEST_F(HostileCsvTest, EchoedFieldsAreEscapedAndCapped) {
  EXPECT_EQ(Read("t.csv", SampleWithField(5, 2, "CAR\x1b[2J")), CsvSkipReason::kBadObjectType);
  EXPECT_EQ(error_, path_ + ":5: unknown OBJECT_TYPE 'CAR\\x1b[2J' (expected AV, AGENT or OTHERS)");
  const std::string header(1 << 20, 'H');
  EXPECT_EQ(Read("h.csv", header + "\n"), CsvSkipReason::kBadHeader);
  EXPECT_LT(error_.size(), 600u) << "a 1 MiB header must not be echoed whole";
  EXPECT_NE(error_.find("... (1048576 bytes)"), std::string::npos) << error_;
}

TEST_F(HostileCsvTest, BinaryFileIsSummarisedNotListed) {
  std::string parquet = "PAR1";
  for (int i = 0; i < 4000; ++i) parquet += static_cast<char>((i * 37) % 256);
  EXPECT_EQ(Read("p.csv", parquet), CsvSkipReason::kBadHeader);
  EXPECT_NE(error_.find(":1: not a text CSV: binary content from the first line on (it starts "
                        "'PAR1\\x00%J"),
            std::string::npos)
      << error_;
  EXPECT_NE(error_.find(", a Parquet file), expected the header TIMESTAMP,"), std::string::npos)
      << error_;
  EXPECT_LT(error_.size() - path_.size(), 220u) << error_;
  for (char c : error_) EXPECT_GE(static_cast<unsigned char>(c), 0x20) << "raw byte in the message";
}

TEST_F(HostileCsvTest, NonRegularAndOversizedFilesAreSkippedAndCountedByTheBuilder) {
  const std::string data = dir_ + "/data";
  fs::create_directories(data);
  fs::copy_file(kSample, data + "/3861.csv");
  fs::create_symlink("/dev/zero", data + "/z.csv");
  ASSERT_EQ(::mkfifo((data + "/f.csv").c_str(), 0644), 0);
  { std::ofstream out(data + "/s.csv"); }
  fs::resize_file(data + "/s.csv", kMaxSceneCsvBytes + 1);
  CacheBuildOptions options;
  std::string error;
  options.inputs = ListSceneFiles(data, &error);
  ASSERT_EQ(options.inputs.size(), 4u);
  options.output_path = dir_ + "/out.cache";
  options.jobs = 1;
  options.show_progress = false;
  CacheBuildSummary summary;
  ASSERT_TRUE(BuildDatasetCache(options, &summary, &error)) << error;
  EXPECT_EQ(summary.scenes_written, 1);
  EXPECT_EQ(summary.skipped["not_regular_file"], 2);
  EXPECT_EQ(summary.skipped["too_large"], 1);
}

TEST(HostileMapTest, HugeNodeCoordinateIsRejectedWithTheRange) {
  const std::string path = FreshDir() + "/m.xml";
  Spit(path,
       "<ArgoverseVectorMap>\n"
       "  <node id=\"1\" x=\"0\" y=\"0\" />\n"
       "  <node id=\"2\" x=\"1e300\" y=\"5\" />\n"
       "</ArgoverseVectorMap>\n");
  VectorMap map;
  std::string error;
  EXPECT_FALSE(ReadVectorMapXml(path, &map, &error));
  EXPECT_EQ(error, path +
                       ":3: node 2 position (1e+300, 5) is outside the accepted range "
                       "[-1e+07, 1e+07] m");
}

TEST(HostileMapTest, FifoAsMapIsRefusedWithoutBlocking) {
  const std::string path = FreshDir() + "/m.xml";
  ASSERT_EQ(::mkfifo(path.c_str(), 0644), 0);
  VectorMap map;
  std::string error;
  EXPECT_FALSE(ReadVectorMapXml(path, &map, &error));
  EXPECT_EQ(error, path + ": is a FIFO, not a regular file");
}

TEST(ByteReaderTest, ZeroLengthReadsAcceptANullDestination) {
  ByteWriter w;
  w.PutInts({});
  w.PutMatrix(MatrixXfR(0, 3));
  ByteReader r(w.bytes());
  std::vector<int32_t> ints;
  MatrixXfR m;
  EXPECT_TRUE(r.GetBytes(nullptr, 0));
  EXPECT_TRUE(r.GetInts(&ints));
  EXPECT_TRUE(r.GetMatrix(&m));
  EXPECT_EQ(m.cols(), 3);
  EXPECT_TRUE(r.AtEnd());
}

TEST(ByteReaderTest, HugeDimensionOfAnEmptyMatrixIsRejected) {
  ByteWriter w;
  w.PutU64(uint64_t{1} << 63);  // rows: negative as Eigen::Index
  w.PutU64(0);
  ByteReader r(w.bytes());
  MatrixXfR m;
  EXPECT_FALSE(r.GetMatrix(&m));
}

TEST(OutputLockTest, SecondHolderFailsAtOnceNamingTheFirst) {
  const std::string dir = FreshDir();
  OutputLock first;
  std::string error;
  ASSERT_TRUE(first.Acquire(dir, OutputKind::kDirectory, &error)) << error;
  // flock is per open file description: a second lock in this process
  // conflicts just as another process's would.
  OutputLock second;
  EXPECT_FALSE(second.Acquire(dir, OutputKind::kDirectory, &error));
  EXPECT_EQ(error, dir + ": in use by another ssli process (pid " + std::to_string(::getpid()) +
                       "); wait for it to finish or choose another output");
  OutputLock file_lock;
  EXPECT_TRUE(file_lock.Acquire(dir + "/x.cache", OutputKind::kFile, &error)) << error;
  EXPECT_TRUE(fs::exists(dir + "/x.cache.lock"));
}

TEST(OutputLockTest, LockOfAKilledProcessIsReleased) {
  const std::string dir = FreshDir();
  const pid_t child = ::fork();
  ASSERT_GE(child, 0);
  if (child == 0) {
    OutputLock lock;
    std::string error;
    if (!lock.Acquire(dir, OutputKind::kDirectory, &error)) ::_exit(1);
    std::ofstream(dir + "/locked") << "1";
    ::pause();
    ::_exit(0);
  }
  while (!fs::exists(dir + "/locked")) ::usleep(1000);
  OutputLock held;
  std::string error;
  EXPECT_FALSE(held.Acquire(dir, OutputKind::kDirectory, &error));
  EXPECT_NE(error.find("pid " + std::to_string(child)), std::string::npos) << error;
  ::kill(child, SIGKILL);
  ::waitpid(child, nullptr, 0);
  OutputLock after;
  EXPECT_TRUE(after.Acquire(dir, OutputKind::kDirectory, &error)) << error;
}

TEST(StaleTemporaryTest, OnlyTemporariesOfDeadProcessesAreRemoved) {
  const std::string dir = FreshDir();
  const std::string path = dir + "/train.cache";
  // A pid that surely is dead: a child that has exited and been reaped.
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string stale = path + ".tmp." + std::to_string(dead);
  const std::string mine = TemporaryPathFor(path);
  const std::string init = path + ".tmp.1";  // pid 1 is alive
  const std::string other_file = dir + "/other.cache.tmp." + std::to_string(dead);
  const std::string not_a_pid = path + ".tmp.x1";
  for (const std::string& p : {stale, mine, init, other_file, not_a_pid}) Spit(p, "x");
  EXPECT_EQ(RemoveStaleTemporaryFiles(path), 1);
  EXPECT_FALSE(fs::exists(stale));
  for (const std::string& p : {mine, init, other_file, not_a_pid}) EXPECT_TRUE(fs::exists(p)) << p;
}

// A directory a command owns (audit, eval): every dead process's temporary
// goes, whatever its output's name; live ones and non-temporaries stay.
TEST(StaleTemporaryTest, DirectoryWideRemovalKeepsLiveAndOtherFiles) {
  const std::string dir = FreshDir();
  const pid_t dead = ::fork();
  if (dead == 0) ::_exit(0);
  ::waitpid(dead, nullptr, 0);
  const std::string d = std::to_string(dead);
  const std::vector<std::string> stale = {dir + "/audit_report.json.tmp." + d,
                                          dir + "/a.b.svg.tmp." + d};
  const std::vector<std::string> kept = {TemporaryPathFor(dir + "/metrics.json"),
                                         dir + "/report.html.tmp.1",  // live: this, init
                                         dir + "/summary.txt",
                                         dir + "/x.tmp.",
                                         dir + "/x.tmp.12ab",
                                         dir + "/.tmp." + d};
  for (const std::string& p : stale) Spit(p, "x");
  for (const std::string& p : kept) Spit(p, "x");
  EXPECT_EQ(RemoveStaleTemporariesIn(dir), 2);
  for (const std::string& p : stale) EXPECT_FALSE(fs::exists(p)) << p;
  for (const std::string& p : kept) EXPECT_TRUE(fs::exists(p)) << p;
}

TEST(CacheMetadataTest, FlippedMetadataByteIsDetected) {
  const std::string path = FreshDir() + "/m.cache";
  DatasetCacheWriter writer;
  std::string error;
  ASSERT_TRUE(writer.Open(path, "{\"frame\":\"robust\"}", &error));
  ASSERT_TRUE(writer.Finish(&error)) << error;
  std::string bytes = Slurp(path);
  bytes[20 + 3] ^= 0x01;  // header: magic 8, version 4, length 8, then the JSON
  Spit(path, bytes);
  DatasetCacheReader reader;
  EXPECT_FALSE(reader.Open(path, &error));
  EXPECT_EQ(error, path + ": corrupted metadata (checksum mismatch)");
}

TEST(CacheDigestTest, SameScenesGiveTheSameDigestWhateverTheMetadata) {
  const std::string dir = FreshDir();
  std::string error;
  auto build = [&](const std::string& name, const std::string& metadata,
                   const std::vector<std::string>& inputs) {
    CacheBuildOptions options;
    options.inputs = inputs;
    options.output_path = dir + "/" + name;
    options.metadata_json = metadata;
    options.show_progress = false;
    CacheBuildSummary summary;
    EXPECT_TRUE(BuildDatasetCache(options, &summary, &error)) << error;
    DatasetCacheReader reader;
    EXPECT_TRUE(reader.Open(options.output_path, &error)) << error;
    uint32_t digest = 0;
    EXPECT_TRUE(reader.ContentDigest(&digest, &error)) << error;
    return digest;
  };
  const std::string data = std::string(SSLI_TEST_DATA_DIR) + "/argoverse_sample/data/";
  const uint32_t a = build("a.cache", "{}", {data + "2645.csv", data + "3700.csv"});
  const uint32_t b = build("b.cache", "{\"x\":1}", {data + "2645.csv", data + "3700.csv"});
  const uint32_t c = build("c.cache", "{}", {data + "2645.csv", data + "3828.csv"});
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);  // same size, other scenes
}

TEST(CacheBuilderTest, AllSkippedRunLeavesTheExistingOutput) {
  const std::string dir = FreshDir();
  const std::string out = dir + "/x.cache";
  Spit(out, "previous good cache");
  Spit(dir + "/bad.csv", "not,a,scene\n");
  CacheBuildOptions options;
  options.inputs = {dir + "/bad.csv"};
  options.output_path = out;
  options.show_progress = false;
  CacheBuildSummary summary;
  std::string error;
  EXPECT_FALSE(BuildDatasetCache(options, &summary, &error));
  EXPECT_EQ(error.rfind(out + ": all 1 scenes were skipped, nothing written", 0), 0u) << error;
  EXPECT_EQ(summary.skipped["bad_header"], 1);
  EXPECT_EQ(Slurp(out), "previous good cache");
  for (const auto& entry : fs::directory_iterator(dir)) {
    EXPECT_EQ(entry.path().string().find(".tmp."), std::string::npos) << entry.path();
  }
}

}  // namespace
}  // namespace ssli::io
