#!/usr/bin/env bash
# `ssli train`'s step with 1 and 2 threads on a free machine and with one
# core busy (a niced competing process, as a compiler on a shared machine
# or another job on a cluster node), through bench/train_command_bench:
#   threads=1            one tape, single-threaded kernels
#   threads=2            the command's default for 2 threads: 2 shards, one
#                        fork and join per pass (nets/sharded_step.h)
#   threads=2 shards=1   the former path: one tape, OpenMP inside every op
#
#   CACHE=out/main_job/train_int/dataset.cache bench/busy_machine.sh
#   STEPS=6 WARMUP=2 WIDTH=128 BUSY_NICE=10 bench/busy_machine.sh
#
# Prints every configuration's line and, per condition, the speed of
# threads=2 over threads=1 (goal: >= 1 with a busy core, ~2 when free).
set -euo pipefail
ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
BENCH=$BUILD_DIR/bench/train_command_bench
: "${CACHE:?CACHE=<a dataset cache> is required}"
STEPS=${STEPS:-6}
WARMUP=${WARMUP:-2}
WIDTH=${WIDTH:-128}
BUSY_NICE=${BUSY_NICE:-10}
common=(--cache="$CACHE" --batch=32 --steps="$STEPS" --warmup="$WARMUP" --net_width="$WIDTH")
log=$(mktemp)
busy=""
trap '[ -n "$busy" ] && kill "$busy" 2>/dev/null; rm -f "$log"' EXIT

measure() {  # measure <condition>
  echo "== $1 ($(uptime | sed 's/.*load/load/'))"
  "$BENCH" "${common[@]}" --threads=1,2 | sed "s/^ssli /ssli condition=$1 /" | tee -a "$log"
  "$BENCH" "${common[@]}" --threads=2 --shards=1 |
    sed "s/^ssli /ssli condition=$1 /; s/parallel=ssli_train/parallel=intra_op/" | tee -a "$log"
}

measure free
nice -n "$BUSY_NICE" sh -c 'while :; do :; done' &
busy=$!
sleep 1
measure busy_core
kill "$busy"
busy=""

/usr/bin/python3 - "$log" <<'PY'
import re, sys
rows = [dict(re.findall(r"(\w+)=(\S+)", l)) for l in open(sys.argv[1]) if l.startswith("ssli ")]
for condition in ("free", "busy_core"):
    got = {(r["parallel"], r["threads"]): float(r["scenes_per_s"]) for r in rows
           if r["condition"] == condition}
    one = got.get(("ssli_train", "1"))
    two = got.get(("ssli_train", "2"))
    intra = got.get(("intra_op", "2"))
    print(f"{condition}: threads=1 {one:.2f} scenes/s, threads=2 {two:.2f} (x{two / one:.2f}), "
          f"former intra-op threads=2 {intra:.2f} (x{intra / one:.2f})")
PY
