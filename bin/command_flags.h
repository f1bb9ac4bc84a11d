// The flags one subcommand accepts: those defined in its own file, the shared
// ones (bin/common_flags.h) its registration lists, and glog's --v and
// --vmodule (every command logs). Anything else is a usage error naming the
// flag and the command, so `ssli inspect --epochs=3` fails instead of being
// silently ignored; `ssli <command> --help` prints exactly this list.
//
//   const std::set<std::string> accepted = ssli::AcceptedFlagNames(command);
//   ssli::ApplyCommandFlagDefaults(command);  // before gflags parses argv
//   ssli::PrintCommandHelp(command, std::cout);
#pragma once

#include <ostream>
#include <set>
#include <string>
#include <vector>

#include <gflags/gflags.h>

#include "bin/command.h"

namespace ssli {

// glog's flags, accepted by every command and listed by `ssli help`.
inline constexpr const char* kLoggingFlags[] = {"v", "vmodule"};

// The command's own and shared flags by name, with its flag notes applied
// (default and help as this command uses them).
std::vector<gflags::CommandLineFlagInfo> CommandFlags(const Command& command);

// The names of CommandFlags(command) and kLoggingFlags.
std::set<std::string> AcceptedFlagNames(const Command& command);

// Makes the command's noted defaults the flags' defaults (before parsing).
void ApplyCommandFlagDefaults(const Command& command);

// "usage: ..." then every flag of CommandFlags() with type, default and help.
void PrintCommandHelp(const Command& command, std::ostream& out);

}  // namespace ssli
