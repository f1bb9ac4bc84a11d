// The subcommand registry of the `ssli` tool. Each bin/<name>_command.cc
// defines its gflags and registers one Command at static-initialisation time:
//
//   SSLI_REGISTER_COMMAND(inspect, "print one scene's summary", "scene,cache,map", RunInspect);
//   SSLI_COMMAND_USAGE(inspect, "ssli inspect --scene=FILE | --cache=FILE --scene=NAME|INDEX");
//   SSLI_COMMAND_FLAG(inspect, scene, "", "a scene file, or a name / index inside --cache");
//
// Flags used by several commands (--data, --map, --out, --threads, ...) are
// defined once in bin/common_flags.cc (gflags names are global); the third
// argument lists the shared ones this command reads. A command accepts only
// its own flags (those defined in its file) and the shared ones it lists:
// any other flag is a usage error (bin/command_flags.h). SSLI_COMMAND_FLAG
// gives a shared flag this command's default (empty: keep) and help text
// (empty: keep), so one concept keeps one name across commands while each
// --help says what the flag means there. Both macros follow the command's
// SSLI_REGISTER_COMMAND in the same file.
//
// A command's Run() receives the arguments left after gflags parsing
// (positional arguments) and returns the process exit code. Per STYLE.md, a
// command only parses flags, fills an Options struct, makes one library call
// and prints the summary.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace ssli {

// A shared flag as one command reads it.
struct CommandFlagNote {
  std::string flag;
  std::string default_value;  // empty: the shared default
  std::string help;           // empty: the shared help text
};

struct Command {
  std::string name;
  std::string summary;
  std::string source_file;   // flags defined in this file are its own
  std::string shared_flags;  // comma-separated names from bin/common_flags.h it reads
  std::function<int(const std::vector<std::string>& args)> run;
  std::string usage;  // the synopsis `--help` prints; empty: "ssli <name> [--flags]"
  std::vector<CommandFlagNote> flag_notes;
};

std::vector<Command>& CommandRegistry();

// The registered command called `name`; nullptr if none.
Command* FindCommand(const std::string& name);

struct CommandRegistrar {
  CommandRegistrar(const char* name, const char* summary, const char* file,
                   const char* shared_flags,
                   std::function<int(const std::vector<std::string>&)> run) {
    CommandRegistry().push_back({name, summary, file, shared_flags, std::move(run), "", {}});
  }
};

// Adds a usage line or a flag note to an already registered command (CHECKs
// that it is registered, i.e. that the macro follows SSLI_REGISTER_COMMAND).
struct CommandNoteRegistrar {
  CommandNoteRegistrar(const char* command, const char* usage);
  CommandNoteRegistrar(const char* command, const char* flag, const char* default_value,
                       const char* help);
};

}  // namespace ssli

#define SSLI_REGISTER_COMMAND(name, summary, shared_flags, fn)                            \
  static ::ssli::CommandRegistrar ssli_command_registrar_##name(#name, summary, __FILE__, \
                                                                shared_flags, fn)
#define SSLI_COMMAND_USAGE(name, usage) \
  static ::ssli::CommandNoteRegistrar ssli_command_usage_##name(#name, usage)
#define SSLI_COMMAND_FLAG(name, flag, default_value, help)                            \
  static ::ssli::CommandNoteRegistrar ssli_command_flag_##name##_##flag(#name, #flag, \
                                                                        default_value, help)
