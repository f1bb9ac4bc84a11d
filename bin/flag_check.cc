#include "bin/flag_check.h"

#include <gflags/gflags.h>

#include "io/echo_text.h"

namespace ssli {

bool CheckCommandFlags(const std::vector<std::string>& args, const std::set<std::string>& accepted,
                       std::string* error) {
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (arg == "--") return true;
    if (arg.size() < 2 || arg[0] != '-') continue;  // positional
    const std::string body = arg.substr(arg[1] == '-' ? 2 : 1);
    const size_t equals = body.find('=');
    const std::string name = body.substr(0, equals);
    gflags::CommandLineFlagInfo info;
    if (!gflags::GetCommandLineFlagInfo(name.c_str(), &info)) {
      gflags::CommandLineFlagInfo negated;
      if (equals == std::string::npos && name.starts_with("no") &&
          gflags::GetCommandLineFlagInfo(name.substr(2).c_str(), &negated) &&
          negated.type == "bool") {
        if (accepted.count(name.substr(2))) continue;
        *error = "--" + name.substr(2) + " is not a flag of this command";
        return false;
      }
      *error = "unknown flag " + io::QuotedExcerpt(arg);
      return false;
    }
    if (!accepted.count(name)) {
      *error = "--" + name + " is not a flag of this command";
      return false;
    }
    std::string value;
    if (equals != std::string::npos) {
      value = body.substr(equals + 1);
    } else if (info.type == "bool") {
      continue;
    } else if (i + 1 < args.size()) {
      value = args[++i];
    } else {
      *error = "flag --" + name + " needs a value";
      return false;
    }
    gflags::FlagSaver restore;  // the trial assignment is undone on scope exit
    if (gflags::SetCommandLineOption(name.c_str(), value.c_str()).empty()) {
      *error = "bad value " + io::QuotedExcerpt(value) + " for --" + name + " (" + info.type + ")";
      return false;
    }
  }
  return true;
}

}  // namespace ssli
