// Checks a command's flags before gflags parses them, so that every usage
// error ends the same way. gflags itself exits with status 1 on an unknown
// flag or a bad value, the code ssli keeps for a run that failed; here both
// are reported as usage errors (exit status 2, docs in
// docs/reliability.md: 0 success, 1 the run failed, 2 usage).
//
//   std::string error;
//   if (!ssli::CheckCommandFlags(args, &error)) { std::cerr << error; return 2; }
#pragma once

#include <set>
#include <string>
#include <vector>

namespace ssli {

// `args` are the command's arguments (no program or command name), `accepted`
// the names of its flags (bin/command_flags.h). False with "unknown flag
// --x", "--epochs is not a flag of this command" or "bad value 'abc' for
// --threads (int32)" for the first bad one. Flags are --name=value, --name value (non-bool), --name
// and
// --noname (bool), with one or two dashes; "--" ends the flags, as in gflags.
bool CheckCommandFlags(const std::vector<std::string>& args, const std::set<std::string>& accepted,
                       std::string* error);

}  // namespace ssli
