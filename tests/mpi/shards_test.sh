#!/usr/bin/env bash
# Split runs join into the unsharded run's outputs (docs/cluster.md): job-array parts (--shard=K/N, then --merge) and MPI ranks.
#
#   shards_test.sh SSLI SAMPLE_DIR CACHE MODEL WORKDIR label|eval|eval_ranks
#
# label       ssli label of the real samples whole, and as 3 parts merged:
#             identical dataset.cache bytes.
# eval        ssli eval --model whole, and as 2 parts merged: identical
#             predictions.csv bytes and metrics.json (the "eval" run
#             information apart).
# eval_ranks  the same with mpirun -np 2 ssli eval instead of the parts.
set -euo pipefail
SSLI=$1 SAMPLE=$2 CACHE=$3 MODEL=$4 WORK=$5 CASE=$6
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
D="$WORK/shards_$CASE"
rm -rf "$D"
mkdir -p "$D"
fail() { echo "FAIL: $*" >&2; exit 1; }
same_metrics() {
  /usr/bin/python3 - "$1" "$2" <<'PY' || fail "metrics.json differs"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for m in (a, b):
    m.pop("eval", None)
sys.exit(0 if a == b else 1)
PY
}
EVAL=(--data="$CACHE" --threads=1 --eval_batch_size=2)

case "$CASE" in
label)
  "$SSLI" label --data="$SAMPLE" --out="$D/whole" --threads=2 > /dev/null
  parts=()
  for k in 0 1 2; do
    "$SSLI" label --data="$SAMPLE" --out="$D/part$k" --threads=1 --shard=$k/3 > /dev/null
    parts+=("$D/part$k")
  done
  "$SSLI" label --merge="$(IFS=,; echo "${parts[*]}")" --out="$D/merged" > "$D/merge.txt"
  grep -q "5 scenes from 3 parts" "$D/merge.txt" || fail "merge did not report 5 scenes"
  cmp "$D/whole/dataset.cache" "$D/merged/dataset.cache" || fail "merged cache differs"
  echo "label: 3 parts merged == the unsharded cache"
  ;;
eval)
  "$SSLI" eval --model="$MODEL" "${EVAL[@]}" --out="$D/whole" > /dev/null
  for k in 0 1; do
    "$SSLI" eval --model="$MODEL" "${EVAL[@]}" --out="$D/part$k" --shard=$k/2 > /dev/null
  done
  "$SSLI" eval --merge="$D/part0,$D/part1" --data="$CACHE" --out="$D/merged" > /dev/null
  cmp "$D/whole/predictions.csv" "$D/merged/predictions.csv" || fail "predictions.csv differs"
  same_metrics "$D/whole/metrics.json" "$D/merged/metrics.json"
  echo "eval: 2 parts merged == the unsharded run"
  ;;
eval_ranks)
  "$SSLI" eval --model="$MODEL" "${EVAL[@]}" --out="$D/whole" > /dev/null
  mpirun -np 2 --oversubscribe --bind-to none "$SSLI" eval --model="$MODEL" "${EVAL[@]}" \
    --out="$D/ranks" > "$D/ranks.txt"
  cmp "$D/whole/predictions.csv" "$D/ranks/predictions.csv" || fail "predictions.csv differs"
  same_metrics "$D/whole/metrics.json" "$D/ranks/metrics.json"
  [ -z "$(ls -A "$D/ranks" | grep '^\.rank')" ] || fail "rank parts left behind"
  echo "eval: mpirun -np 2 == one process"
  ;;
*)
  fail "unknown case $CASE"
  ;;
esac
