// Deprecated flag names. Each concept has one flag name across the
// subcommands (the README's command table): worker threads are --threads,
// a predictions file is --predictions, a step budget is --max_steps. The
// names used before are kept as deprecated aliases: for a command that has
// the new flag, `--old=value` is read as `--new=value` with a warning on
// stderr; for any other command the old name is an unknown flag.
//
//   std::vector<std::string> warnings;
//   args = ssli::RenameDeprecatedFlags(args, accepted, &warnings);
#pragma once

#include <set>
#include <string>
#include <vector>

namespace ssli {

struct DeprecatedFlag {
  const char* old_name;
  const char* new_name;
};

inline constexpr DeprecatedFlag kDeprecatedFlags[] = {
    {"jobs", "threads"},                 // generate, cache, label
    {"eval_threads", "threads"},         // eval
    {"sensitivity_threads", "threads"},  // sensitivity
    {"parallel", "threads"},             // ablate: runs at a time, one thread each
    {"audit_predictions", "predictions"},
    {"budget", "max_steps"},  // ablate
};

// `args` (the command's arguments) with every deprecated name whose new name
// is in `accepted` replaced by the new one, and one warning per replacement
// ("--jobs is deprecated: use --threads"). Arguments after "--" are kept.
std::vector<std::string> RenameDeprecatedFlags(const std::vector<std::string>& args,
                                               const std::set<std::string>& accepted,
                                               std::vector<std::string>* warnings);

}  // namespace ssli
