#!/usr/bin/env bash
# A/B of `ssli eval` between two builds, interleaved (old, new per precision
# and round) so that load noise falls on both alike; compare the fastest
# wall of each (docs/kernels.md, "Where an evaluation's time goes"):
#
#   flock /work/bench.lock bench/high_priority.sh bench/ab_eval.sh \
#     OLD_SSLI NEW_SSLI CKPT CACHE OUT_DIR [ROUNDS] [PRECISIONS]
#
# OLD_SSLI / NEW_SSLI: commands that run the two `ssli` binaries (a wrapper
# script may set LD_LIBRARY_PATH for a copied build). ROUNDS defaults to 2,
# PRECISIONS to "bf16 f32". Prints per run the wall, user and system time,
# the peak RSS, the thread-seconds of metrics.json and the sha256 of
# predictions.csv (the outputs of the two builds must match).
set -euo pipefail
if [[ $# -lt 5 ]]; then
  sed -n '2,13p' "$0" >&2
  exit 2
fi
old=$1 new=$2 ckpt=$3 cache=$4 out=$5
rounds=${6:-2}
precisions=${7:-bf16 f32}
mkdir -p "$out"
for round in $(seq 1 "$rounds"); do
  for precision in $precisions; do
    for side in old new; do
      bin=$old
      [[ $side == new ]] && bin=$new
      dir=$out/${side}_${precision}
      echo "== $side $precision round $round $(date -u +%T) $(uptime)"
      /usr/bin/time -f "wall %e s user %U s sys %S s maxrss %M KB" \
        $bin eval --model="$ckpt" --data="$cache" --out="$dir" --threads=2 \
        --precision="$precision" 2>&1 | grep -E "^(wall|evaluated)"
      sha256sum "$dir/predictions.csv" | cut -c1-16
      # metrics.json without its timing fields (they differ run to run).
      /usr/bin/python3 -c '
import hashlib, json, sys
j = json.load(open(sys.argv[1]))
for key in ("seconds", "scoring_seconds", "predict_seconds"):
    j["eval"].pop(key, None)
print("metrics.json (timing fields apart)",
      hashlib.sha256(json.dumps(j, sort_keys=True).encode()).hexdigest()[:16])' "$dir/metrics.json"
    done
  done
done
echo "finished $(date -u +%T)"
