#include "bin/common_flags.h"

DEFINE_string(data, "", "directory of Argoverse-format .csv scenes (or one .csv file)");
DEFINE_string(map, "", "vector-map XML file, or a directory of <CITY_NAME>.xml maps; empty = map-free");
DEFINE_string(out, "", "output file or directory");
DEFINE_bool(overwrite, false,
            "replace a non-empty --out (generate: <out>/<split>; train: removes an earlier run's "
            "files)");
DEFINE_string(scene, "", "a scene .csv file, or a scene name / record index inside --cache");
DEFINE_string(cache, "", "dataset cache file");
DEFINE_int32(jobs, 2, "worker threads");
DEFINE_int32(seed, 1, "random seed");
DEFINE_string(frame, "robust", "target frame: robust (SPEC §1 default: smoothed observed heading) or paper (raw p19 - p18)");
// Training (`ssli train`, `ssli ablate`).
DEFINE_string(train, "", "labeled training cache (`ssli label`'s OUT/dataset.cache)");
DEFINE_string(val, "",
              "labeled validation cache (train: target minFDE_6 / MR_6 each --val_every epochs, "
              "empty: none, best.ckpt by training loss)");
DEFINE_int32(batch_size, 32, "scenes per batch (adam; paper: 32); the fixed batch size (lbfgs)");
DEFINE_double(lr, 1e-3, "Adam learning rate (paper: 1e-3)");
DEFINE_double(lr_decayed, 1e-4, "learning rate after the decay point (paper: 1e-4)");
DEFINE_int32(net_width, 128, "network width (SPEC §5: 128; smaller for quick experiments)");
