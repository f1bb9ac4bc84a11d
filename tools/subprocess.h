// Runs an external program (netgenerate, netconvert, randomTrips.py, sumo)
// without a shell: posix_spawnp with an argument vector, a working
// directory, extra environment variables, and stdout + stderr appended to a
// log file. The command line is appended to the log first (shell-quoted), so
// every work directory records exactly how its files were made.
//
// The child dies with its parent: it runs under util-linux's
// `setpriv --pdeathsig KILL` (Debian's essential util-linux), so a caller
// killed by SIGKILL leaves no simulator running (docs/reliability.md). The
// signal is tied to the calling thread, which waits for the child.
//
//   ssli::tools::SubprocessOptions options;
//   options.working_dir = work_dir;
//   options.log_path = work_dir + "/commands.log";
//   options.environment = {{"SUMO_HOME", "/usr/share/sumo"}};
//   std::string error;
//   if (!ssli::tools::RunSubprocess({"sumo", "-c", "run.sumocfg"}, options, &error)) ...
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace ssli::tools {

struct SubprocessOptions {
  // Directory the child runs in; empty = the caller's.
  std::string working_dir;
  // stdout and stderr are appended here (created if missing); empty = both
  // go to /dev/null. The command line is written first, as a "$ ..." line.
  std::string log_path;
  // Set (or override) these variables in the child's environment.
  std::vector<std::pair<std::string, std::string>> environment;
};

// Runs argv[0] (searched on PATH before the start) and waits. False with
// "<program>: <reason> (log: <log_path>)" if it cannot start, is killed by a
// signal or exits non-zero.
bool RunSubprocess(const std::vector<std::string>& argv, const SubprocessOptions& options,
                   std::string* error);

// The argument vector as a copy-pasteable shell command line.
std::string ShellQuoteCommand(const std::vector<std::string>& argv);

}  // namespace ssli::tools
