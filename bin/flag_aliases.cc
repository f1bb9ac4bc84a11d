#include "bin/flag_aliases.h"

namespace ssli {

std::vector<std::string> RenameDeprecatedFlags(const std::vector<std::string>& args,
                                               const std::set<std::string>& accepted,
                                               std::vector<std::string>* warnings) {
  std::vector<std::string> renamed;
  bool flags_ended = false;
  for (const std::string& arg : args) {
    flags_ended = flags_ended || arg == "--";
    const size_t dashes = arg.starts_with("--") ? 2 : arg.starts_with("-") ? 1 : 0;
    const std::string body = arg.substr(dashes);
    const std::string name = body.substr(0, body.find('='));
    const DeprecatedFlag* match = nullptr;
    for (const DeprecatedFlag& d : kDeprecatedFlags)
      if (name == d.old_name && accepted.count(d.new_name)) match = &d;
    if (flags_ended || dashes == 0 || match == nullptr) {
      renamed.push_back(arg);
      continue;
    }
    renamed.push_back("--" + std::string(match->new_name) + body.substr(name.size()));
    warnings->push_back("--" + name + " is deprecated: use --" + match->new_name);
  }
  return renamed;
}

}  // namespace ssli
