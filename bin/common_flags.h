// Flags shared by several subcommands. gflags names are process-global, so a
// flag used by more than one command is defined once, in common_flags.cc, and
// each command lists the shared flags it reads in its registration (they are
// shown by `ssli <command> --help`).
#pragma once

#include <gflags/gflags.h>

DECLARE_string(data);         // scenes: a directory of .csv files (or one file)
DECLARE_string(map);          // a vector-map XML file or a directory of <CITY_NAME>.xml
DECLARE_string(out);          // output file or directory
DECLARE_bool(overwrite);      // replace a non-empty output (generate, train)
DECLARE_string(scene);        // one scene: .csv path, or name / index inside --cache
DECLARE_string(cache);        // a dataset cache file
DECLARE_int32(threads);       // threads of this process (per-command default)
DECLARE_int32(seed);          // random seed
DECLARE_string(frame);        // target frame: robust (SPEC §1 default) or paper
DECLARE_string(train);        // a labeled training cache
DECLARE_string(val);          // a labeled validation cache
DECLARE_int32(batch_size);    // scenes per training batch
DECLARE_double(lr);           // Adam learning rate ...
DECLARE_double(lr_decayed);   // ... after the decay point
DECLARE_int32(net_width);     // network width (SPEC §5: 128)
DECLARE_string(a2a_init);     // A2A residual init: zero or lanegcn (nets/net_config.h)
DECLARE_string(precision);    // f32 or bf16 products (nets/precision.h; bin/precision_flag.h)
DECLARE_string(shard);        // K/N: one part of a job array
DECLARE_string(merge);        // comma list of part outputs to join
DECLARE_string(predictions);  // a predictions.csv (eval, audit)
DECLARE_int64(max_steps);     // step budget (train, ablate)

#include <string>
#include <vector>

namespace ssli {

// "K/N" (--shard) -> part K of N, 0 <= K < N; false with a message otherwise.
bool ParseShardFlag(const std::string& text, int* shard, int* num_shards, std::string* error);
// "a,b,,c" -> {"a", "b", "c"} (--merge).
std::vector<std::string> SplitCommas(const std::string& text);

}  // namespace ssli
