// ssli: one command with subcommands. `ssli help` lists them;
// `ssli <command> --help` prints that command's flags. Exit status: 0
// success, 1 the run failed (bad input data, I/O), 2 usage (no command, an
// unknown command or flag, a bad flag value, a missing required flag).
#include <gflags/gflags.h>
#include <glog/logging.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>
#include <vector>

#include "bin/command.h"
#include "bin/flag_check.h"
#include "io/echo_text.h"
#include "solver/rank_group.h"

namespace ssli {

std::vector<Command>& CommandRegistry() {
  static std::vector<Command> registry;
  return registry;
}

namespace {

void PrintCommands(std::ostream& out = std::cout) {
  auto commands = CommandRegistry();
  std::sort(commands.begin(), commands.end(),
            [](const Command& a, const Command& b) { return a.name < b.name; });
  out << "usage: ssli <command> [--flags]\n\ncommands:\n";
  for (const Command& c : commands) {
    out << "  " << c.name << std::string(c.name.size() < 12 ? 12 - c.name.size() : 1, ' ')
              << c.summary << "\n";
  }
  out << "\n`ssli <command> --help` lists a command's flags.\n";
}

void PrintCommandHelp(const Command& command) {
  std::cout << "ssli " << command.name << ": " << command.summary << "\n\nflags:\n";
  std::vector<gflags::CommandLineFlagInfo> flags;
  gflags::GetAllFlags(&flags);
  // By name, the command's own and the shared ones together.
  std::sort(flags.begin(), flags.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  const std::string shared = "," + command.shared_flags + ",";
  for (const auto& f : flags) {
    const bool is_shared = f.filename.find("common_flags") != std::string::npos &&
                           shared.find("," + f.name + ",") != std::string::npos;
    if (f.filename != command.source_file && !is_shared) continue;
    std::cout << "  --" << f.name << " (" << f.type << ", default \"" << f.default_value
              << "\")\n      " << f.description << "\n";
  }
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
  if (!std::strcmp(argv[1], "help") || !std::strcmp(argv[1], "--help") ||
      !std::strcmp(argv[1], "-h")) {
    if (argc >= 3) argv[1] = argv[2], argv[2] = const_cast<char*>("--help");
    else {
      ssli::PrintCommands();
      return 0;
    }
  }
  const std::string name = argv[1];
  auto& registry = CommandRegistry();
  auto it = std::find_if(registry.begin(), registry.end(),
                         [&](const ssli::Command& c) { return c.name == name; });
  if (it == registry.end()) {
    std::cerr << "ssli: unknown command " << ssli::QuotedExcerpt(name) << "\n\n";
    ssli::PrintCommands(std::cerr);
    return 2;
  }
  for (int i = 2; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--help") || !std::strcmp(argv[i], "-h")) {
      ssli::PrintCommandHelp(*it);
      return 0;
    }
  }
  std::string flag_error;
  if (!ssli::CheckCommandFlags(std::vector<std::string>(argv + 2, argv + argc), &flag_error)) {
    std::cerr << "ssli " << name << ": " << flag_error << " (`ssli " << name
              << " --help` lists its flags)\n";
    return 2;
  }
  // Parse the command's flags; argv[1] (the command name) is skipped.
  std::vector<char*> args = {argv[0]};
  for (int i = 2; i < argc; ++i) args.push_back(argv[i]);
  int n = static_cast<int>(args.size());
  char** p = args.data();
  gflags::SetUsageMessage("ssli " + name);
  gflags::ParseCommandLineFlags(&n, &p, /*remove_flags=*/true);
  std::vector<std::string> positional(p + 1, p + n);
  return it->run(positional);
}

}  // namespace
