// ssli: one command with subcommands. `ssli help` lists them;
// `ssli <command> --help` prints that command's flags; `ssli --version` the
// build. Exit status: 0 success, 1 the run failed (bad input data, I/O), 2
// usage (no command, an unknown command, a flag the command does not take, a
// bad flag value, a missing required flag).
#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <set>
#include <string>
#include <vector>

#include <gflags/gflags.h>
#include <glog/logging.h>

#include "bin/command.h"
#include "bin/command_flags.h"
#include "bin/flag_aliases.h"
#include "bin/flag_check.h"
#include "bin/version.h"
#include "io/echo_text.h"
#include "solver/rank_group.h"

namespace ssli {
namespace {

void PrintCommands(std::ostream& out = std::cout) {
  auto commands = CommandRegistry();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  out << "usage: ssli <command> [--flags]\n       ssli --version\n\ncommands:\n";
  for (const Command& c : commands) {
    out << "  " << c.name << std::string(c.name.size() < 12 ? 12 - c.name.size() : 1, ' ')
        << c.summary << "\n";
  }
  out << "\n`ssli <command> --help` lists a command's flags; every command also takes glog's "
         "--v and --vmodule.\n";
}

}  // namespace
}  // namespace ssli

namespace {

int RunMain(int argc, char** argv);

}  // namespace

// Under mpirun every rank runs the command (solver/rank_group.h); only
// rank 0 prints its results, every rank its errors.
int main(int argc, char** argv) {
  ssli::solver::RankGroup::Init(&argc, &argv);
  if (!ssli::solver::RankGroup::World().is_root()) std::freopen("/dev/null", "w", stdout);
  const int code = RunMain(argc, argv);
  std::fflush(stdout);
  ssli::solver::RankGroup::Finalize();
  return code;
}

namespace {

int RunMain(int argc, char** argv) {
  using ssli::CommandRegistry;
  FLAGS_logtostderr = true;
  google::InitGoogleLogging(argv[0]);
  if (argc < 2) {
    ssli::PrintCommands(std::cerr);
    return 2;
  }
  if (!std::strcmp(argv[1], "--version") || !std::strcmp(argv[1], "version")) {
    std::cout << ssli::VersionText();
    return 0;
  }
  if (!std::strcmp(argv[1], "help") || !std::strcmp(argv[1], "--help") ||
      !std::strcmp(argv[1], "-h")) {
    if (argc >= 3)
      argv[1] = argv[2], argv[2] = const_cast<char*>("--help");
    else {
      ssli::PrintCommands();
      return 0;
    }
  }
  const std::string name = argv[1];
  const ssli::Command* command = ssli::FindCommand(name);
  if (command == nullptr) {
    std::cerr << "ssli: unknown command " << ssli::io::QuotedExcerpt(name) << "\n\n";
    ssli::PrintCommands(std::cerr);
    return 2;
  }
  ssli::ApplyCommandFlagDefaults(*command);
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      ssli::PrintCommandHelp(*command, std::cout);
      return 0;
    }
  }
  const std::set<std::string> accepted = ssli::AcceptedFlagNames(*command);
  std::vector<std::string> warnings;
  std::vector<std::string> args = ssli::RenameDeprecatedFlags(
      std::vector<std::string>(argv + 2, argv + argc), accepted, &warnings);
  for (const std::string& w : warnings) std::cerr << "ssli " << name << ": " << w << "\n";
  std::string flag_error;
  if (!ssli::CheckCommandFlags(args, accepted, &flag_error)) {
    std::cerr << "ssli " << name << ": " << flag_error << " (`ssli " << name
              << " --help` lists its flags)\n";
    return 2;
  }
  // Parse the command's flags; argv[1] (the command name) is skipped.
  std::vector<char*> parse_args = {argv[0]};
  for (std::string& a : args) parse_args.push_back(a.data());
  int n = static_cast<int>(parse_args.size());
  char** p = parse_args.data();
  gflags::SetUsageMessage("ssli " + name);
  gflags::ParseCommandLineFlags(&n, &p, /*remove_flags=*/true);
  std::vector<std::string> positional(p + 1, p + n);
  return command->run(positional);
}

}  // namespace
