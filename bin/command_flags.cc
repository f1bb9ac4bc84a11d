#include "bin/command_flags.h"

#include <algorithm>

#include <glog/logging.h>

#include "bin/common_flags.h"

namespace ssli {

std::vector<gflags::CommandLineFlagInfo> CommandFlags(const Command& command) {
  const std::vector<std::string> shared = SplitCommas(command.shared_flags);
  std::vector<gflags::CommandLineFlagInfo> all, own;
  gflags::GetAllFlags(&all);
  for (gflags::CommandLineFlagInfo& f : all) {
    const bool is_shared = f.filename.find("bin/common_flags.cc") != std::string::npos &&
                           std::find(shared.begin(), shared.end(), f.name) != shared.end();
    if (f.filename != command.source_file && !is_shared) continue;
    for (const CommandFlagNote& note : command.flag_notes) {
      if (note.flag != f.name) continue;
      if (!note.default_value.empty()) f.default_value = note.default_value;
      if (!note.help.empty()) f.description = note.help;
    }
    own.push_back(std::move(f));
  }
  // By name, the command's own and the shared ones together.
  std::sort(own.begin(), own.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  return own;
}

std::set<std::string> AcceptedFlagNames(const Command& command) {
  std::set<std::string> names(std::begin(kLoggingFlags), std::end(kLoggingFlags));
  for (const auto& f : CommandFlags(command)) names.insert(f.name);
  return names;
}

void ApplyCommandFlagDefaults(const Command& command) {
  for (const CommandFlagNote& note : command.flag_notes) {
    if (note.default_value.empty()) continue;
    CHECK(!gflags::SetCommandLineOptionWithMode(note.flag.c_str(), note.default_value.c_str(),
                                                gflags::SET_FLAGS_DEFAULT)
               .empty())
        << "ssli " << command.name << ": bad noted default for --" << note.flag;
  }
}

void PrintCommandHelp(const Command& command, std::ostream& out) {
  out << "ssli " << command.name << ": " << command.summary << "\n\nusage: "
      << (command.usage.empty() ? "ssli " + command.name + " [--flags]" : command.usage)
      << "\n\nflags:\n";
  for (const auto& f : CommandFlags(command)) {
    out << "  --" << f.name << " (" << f.type << ", default \"" << f.default_value << "\")\n      "
        << f.description << "\n";
  }
}

}  // namespace ssli
