#include "tools/subprocess.h"

#include <filesystem>

#include <gtest/gtest.h>

#include "io/atomic_file.h"

namespace ssli::tools {
namespace {

TEST(SubprocessTest, RunsInTheWorkingDirectoryWithEnvironmentAndLog) {
  const std::string dir = ::testing::TempDir() + "/subprocess_test";
  std::filesystem::create_directories(dir);
  const std::string log = dir + "/commands.log";
  std::filesystem::remove(log);
  SubprocessOptions options;
  options.working_dir = dir;
  options.log_path = log;
  options.environment = {{"SSLI_TEST_VALUE", "it's here"}};
  std::string error;
  ASSERT_TRUE(
      RunSubprocess({"sh", "-c", "pwd; echo \"$SSLI_TEST_VALUE\"; echo oops >&2"}, options, &error))
      << error;
  std::string text;
  ASSERT_TRUE(io::ReadFileToString(log, &text, &error)) << error;
  const std::string canonical = std::filesystem::canonical(dir).string();
  EXPECT_EQ(text, "$ (cd " + dir + ") sh -c 'pwd; echo \"$SSLI_TEST_VALUE\"; echo oops >&2'\n" +
                      canonical + "\nit's here\noops\n");
}

TEST(SubprocessTest, ReportsExitStatusAndMissingPrograms) {
  std::string error;
  EXPECT_FALSE(RunSubprocess({"sh", "-c", "exit 3"}, SubprocessOptions{}, &error));
  EXPECT_EQ(error, "sh: exited with status 3");
  EXPECT_FALSE(RunSubprocess({"ssli-no-such-program"}, SubprocessOptions{}, &error));
  EXPECT_EQ(error.rfind("ssli-no-such-program: cannot start: ", 0), 0u) << error;
}

TEST(SubprocessTest, ShellQuoting) {
  EXPECT_EQ(ShellQuoteCommand({"sumo", "--seed", "7", "--route-files", "a.xml,b.xml"}),
            "sumo --seed 7 --route-files a.xml,b.xml");
  EXPECT_EQ(ShellQuoteCommand({"-t", "type=\"car\" x", "it's", ""}),
            "-t 'type=\"car\" x' 'it'\\''s' ''");
}

}  // namespace
}  // namespace ssli::tools
