#include "io/atomic_directory.h"

#include <unistd.h>

#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "io/atomic_file.h"
#include "io/output_files.h"
#include "tests/io/file_text.h"

namespace ssli::io {
namespace {

namespace fs = std::filesystem;
using testing_io::Slurp;
using testing_io::Spit;

fs::path FreshDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) /
                       ("ssli_atomic_directory_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(AtomicDirectoryTest, PublishesIntoAnAbsentPath) {
  const fs::path root = FreshDir("absent");
  const std::string dir = (root / "train").string(), staged = TemporaryPathFor(dir);
  fs::create_directory(staged);
  Spit(staged + "/1.csv", "new\n");
  std::string error;
  ASSERT_TRUE(PublishDirectory(staged, dir, &error)) << error;
  EXPECT_EQ(Slurp(dir + "/1.csv"), "new\n");
  EXPECT_FALSE(fs::exists(staged));
  fs::remove_all(root);
}

TEST(AtomicDirectoryTest, ReplacesAnExistingDirectoryWhole) {
  // The old tree's files do not survive beside the new ones.
  const fs::path root = FreshDir("replace");
  const std::string dir = (root / "train").string(), staged = TemporaryPathFor(dir);
  fs::create_directories(dir + "/sub");
  Spit(dir + "/1.csv", "old\n");
  Spit(dir + "/2.csv", "old only\n");
  Spit(dir + "/sub/x", "old\n");
  fs::create_directory(staged);
  Spit(staged + "/1.csv", "new\n");
  std::string error;
  ASSERT_TRUE(PublishDirectory(staged, dir, &error)) << error;
  EXPECT_EQ(Slurp(dir + "/1.csv"), "new\n");
  EXPECT_FALSE(fs::exists(dir + "/2.csv"));
  EXPECT_FALSE(fs::exists(dir + "/sub"));
  EXPECT_FALSE(fs::exists(staged));
  EXPECT_EQ(std::distance(fs::directory_iterator(root), fs::directory_iterator()), 1);
  fs::remove_all(root);
}

TEST(AtomicDirectoryTest, AFileInTheWayIsAnErrorAndTheStagedTreeIsRemoved) {
  const fs::path root = FreshDir("file");
  const std::string dir = (root / "train").string(), staged = TemporaryPathFor(dir);
  Spit(dir, "a file\n");
  fs::create_directory(staged);
  std::string error;
  EXPECT_FALSE(PublishDirectory(staged, dir, &error));
  EXPECT_EQ(error, dir + ": exists and is not a directory");
  EXPECT_EQ(Slurp(dir), "a file\n");
  EXPECT_FALSE(fs::exists(staged));
  fs::remove_all(root);
}

TEST(AtomicDirectoryTest, StagedDirectoriesOfDeadProcessesAreRemoved) {
  // pid 2^22 + 1 is above Linux's pid_max limit, so no process has it.
  const fs::path root = FreshDir("stale");
  const std::string dir = (root / "train").string();
  fs::create_directories(dir + ".tmp.4194305/sub");
  Spit(dir + ".tmp.4194305/sub/1.csv", "killed\n");
  fs::create_directories(TemporaryPathFor(dir));  // this process's: kept
  EXPECT_EQ(RemoveStaleTemporaryFiles(dir), 1);
  EXPECT_FALSE(fs::exists(dir + ".tmp.4194305"));
  EXPECT_TRUE(fs::exists(TemporaryPathFor(dir)));
  fs::remove_all(root);
}

}  // namespace
}  // namespace ssli::io
