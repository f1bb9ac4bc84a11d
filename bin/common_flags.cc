#include "bin/common_flags.h"

DEFINE_string(data, "", "directory of Argoverse-format .csv scenes (or one .csv file)");
DEFINE_string(map, "", "vector-map XML file, or a directory of <CITY_NAME>.xml maps; empty = map-free");
DEFINE_string(out, "", "output file or directory");
DEFINE_string(scene, "", "a scene .csv file, or a scene name / record index inside --cache");
DEFINE_string(cache, "", "dataset cache file");
DEFINE_int32(jobs, 2, "worker threads");
DEFINE_int32(seed, 1, "random seed");
DEFINE_string(frame, "robust", "target frame: robust (SPEC §1 default: smoothed observed heading) or paper (raw p19 - p18)");
