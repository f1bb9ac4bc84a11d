#include "tools/subprocess.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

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

// True while `pid` is a process that has not ended (a zombie has ended).
bool Running(pid_t pid) {
  std::ifstream stat("/proc/" + std::to_string(pid) + "/stat");
  std::string text;
  if (!std::getline(stat, text)) return false;
  const size_t paren = text.rfind(')');
  return paren != std::string::npos && paren + 2 < text.size() && text[paren + 2] != 'Z';
}

TEST(SubprocessTest, ChildDiesWhenItsCallerIsKilled) {
  const std::string dir = ::testing::TempDir() + "/subprocess_orphan_test";
  std::filesystem::create_directories(dir);
  const std::string pid_file = dir + "/child.pid";
  std::filesystem::remove(pid_file);
  const pid_t caller = ::fork();
  ASSERT_GE(caller, 0);
  if (caller == 0) {
    std::string error;
    RunSubprocess({"sh", "-c",
                   "echo $$ > " + pid_file + ".tmp && mv " + pid_file + ".tmp " + pid_file +
                       " && exec sleep 60"},
                  SubprocessOptions{}, &error);
    ::_exit(0);
  }
  pid_t child = 0;
  for (int i = 0; i < 500 && child == 0; ++i) {
    std::ifstream in(pid_file);
    if (!(in >> child)) child = 0;
    if (child == 0) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_GT(child, 0) << "the child never started";
  EXPECT_TRUE(Running(child));
  ::kill(caller, SIGKILL);
  int status = 0;
  ASSERT_EQ(::waitpid(caller, &status, 0), caller);
  bool ended = false;
  for (int i = 0; i < 500 && !ended; ++i) {
    ended = !Running(child);
    if (!ended) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  if (!ended) ::kill(child, SIGKILL);
  EXPECT_TRUE(ended) << "the child outlived its killed caller";
}

TEST(SubprocessTest, ShellQuoting) {
  EXPECT_EQ(ShellQuoteCommand({"sumo", "--seed", "7", "--route-files", "a.xml,b.xml"}),
            "sumo --seed 7 --route-files a.xml,b.xml");
  EXPECT_EQ(ShellQuoteCommand({"-t", "type=\"car\" x", "it's", ""}),
            "-t 'type=\"car\" x' 'it'\\''s' ''");
}

}  // namespace
}  // namespace ssli::tools
