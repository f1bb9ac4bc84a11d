#include "bin/command.h"

#include <algorithm>

#include <glog/logging.h>

namespace ssli {

std::vector<Command>& CommandRegistry() {
  static std::vector<Command> registry;
  return registry;
}

Command* FindCommand(const std::string& name) {
  auto& registry = CommandRegistry();
  auto it = std::find_if(registry.begin(), registry.end(),
                         [&](const Command& c) { return c.name == name; });
  return it == registry.end() ? nullptr : &*it;
}

CommandNoteRegistrar::CommandNoteRegistrar(const char* command, const char* usage) {
  Command* c = FindCommand(command);
  CHECK(c != nullptr) << "SSLI_COMMAND_USAGE before SSLI_REGISTER_COMMAND(" << command << ")";
  c->usage = usage;
}

CommandNoteRegistrar::CommandNoteRegistrar(const char* command, const char* flag,
                                           const char* default_value, const char* help) {
  Command* c = FindCommand(command);
  CHECK(c != nullptr) << "SSLI_COMMAND_FLAG before SSLI_REGISTER_COMMAND(" << command << ")";
  c->flag_notes.push_back({flag, default_value, help});
}

}  // namespace ssli
