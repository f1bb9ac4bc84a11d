#include "bin/common_flags.h"

#include <algorithm>
#include <cstdio>

DEFINE_string(data, "",
              "directory of Argoverse v1 .csv scenes and/or Argoverse 2 scenario folders "
              "(scenario_<id>.parquet), or one such file");
DEFINE_string(map, "",
              "vector-map XML file, or a directory of <CITY_NAME>.xml or "
              "pruned_argoverse_<CITY_NAME>_<id>_vector_map.xml maps; empty = map-free (an AV2 "
              "scenario uses the log_map_archive JSON beside it)");
DEFINE_string(out, "", "output file or directory");
DEFINE_bool(overwrite, false,
            "replace a non-empty --out (generate: <out>/<split>; train: removes an earlier run's "
            "files)");
DEFINE_string(scene, "",
              "a scene .csv (AV1) or scenario_<id>.parquet (AV2) file, or a scene name / record "
              "index inside --cache");
DEFINE_string(cache, "", "dataset cache file");
DEFINE_int32(threads, 2, "threads of this process");
DEFINE_int32(seed, 1, "random seed");
DEFINE_string(frame, "robust",
              "target frame: robust (SPEC §1 default: smoothed observed "
              "heading) or paper (raw p19 - p18)");
// Training (`ssli train`, `ssli ablate`).
DEFINE_string(train, "", "labeled training cache (`ssli label`'s OUT/dataset.cache)");
DEFINE_string(val, "",
              "labeled validation cache (train: target minFDE_6 / MR_6 each "
              "--val_every epochs, "
              "empty: none, best.ckpt by training loss)");
DEFINE_int32(batch_size, 32, "scenes per batch (adam; paper: 32); the fixed batch size (lbfgs)");
DEFINE_double(lr, 1e-3, "Adam learning rate (paper: 1e-3)");
DEFINE_double(lr_decayed, 1e-4, "learning rate after the decay point (paper: 1e-4)");
DEFINE_string(precision, "f32",
              "products: f32, or bf16 (bfloat16 operands; float32 accumulation, weights and "
              "optimiser state; needs a CPU with AVX512_BF16)");
DEFINE_int32(net_width, 128, "network width (SPEC §5: 128; smaller for quick experiments)");
DEFINE_string(a2a_init, "zero",
              "how the A2A blocks start: zero (each residual branch's last norm scale 0, so "
              "the net starts as its no-A2A variant) or lanegcn (LaneGCN's init); "
              "docs/design.md §5");

DEFINE_string(shard, "",
              "K/N: do only part K of N (0-based) of the run, for a cluster job array; "
              "join the parts' --out directories with --merge");
DEFINE_string(merge, "",
              "comma list of --shard output directories, in part order: joined "
              "into --out "
              "(the unsharded run's outputs)");

DEFINE_string(predictions, "",
              "a predictions.csv (scene,track,mode,prob,step,x,y; city coordinates)");
DEFINE_int64(max_steps, -1, "stop after this many steps");

namespace ssli {

bool ParseShardFlag(const std::string& text, int* shard, int* num_shards, std::string* error) {
  int k = -1, n = -1;
  char tail = 0;
  if (std::sscanf(text.c_str(), "%d/%d%c", &k, &n, &tail) != 2 || n < 1 || k < 0 || k >= n) {
    *error = "--shard=" + text + ": must be K/N with 0 <= K < N (e.g. 0/4)";
    return false;
  }
  *shard = k;
  *num_shards = n;
  return true;
}

std::vector<std::string> SplitCommas(const std::string& text) {
  std::vector<std::string> parts;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    if (comma > start) parts.push_back(text.substr(start, comma - start));
    start = comma + 1;
  }
  return parts;
}

}  // namespace ssli
