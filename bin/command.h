// The subcommand registry of the `ssli` tool. Each bin/<name>_command.cc
// defines its gflags and registers one Command at static-initialisation time:
//
//   SSLI_REGISTER_COMMAND(inspect, "print one scene's summary", "scene,cache,map", RunInspect);
//
// Flags used by several commands (--data, --map, --out, ...) are defined once
// in bin/common_flags.cc (gflags names are global); the third argument lists
// the shared ones this command reads so its --help shows them.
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

struct Command {
  std::string name;
  std::string summary;
  std::string source_file;  // flags defined in this file are its --help
  std::string shared_flags;  // comma-separated names from bin/common_flags.h it reads
  std::function<int(const std::vector<std::string>& args)> run;
};

std::vector<Command>& CommandRegistry();

struct CommandRegistrar {
  CommandRegistrar(const char* name, const char* summary, const char* file,
                   const char* shared_flags,
                   std::function<int(const std::vector<std::string>&)> run) {
    CommandRegistry().push_back({name, summary, file, shared_flags, std::move(run)});
  }
};

}  // namespace ssli

#define SSLI_REGISTER_COMMAND(name, summary, shared_flags, fn)                              \
  static ::ssli::CommandRegistrar ssli_command_registrar_##name(#name, summary, __FILE__, \
                                                                 shared_flags, fn)
