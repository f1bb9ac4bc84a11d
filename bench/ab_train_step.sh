#!/usr/bin/env bash
# Interleaved A/B of the training step of two builds (bench/README.md): OLD and NEW are
# their build/bench directories, CACHE a labeled cache; PAIRS pairs, OLD first in each.
# Compare the fastest (and median) min_step_ms and cpu_ms of each build. Run it as
# `nice -n -20 flock /work/bench.lock bench/ab_train_step.sh` when other work shares
# the machine.
set -euo pipefail
: "${OLD:?OLD=<old build>/bench}" "${NEW:?NEW=<new build>/bench}" "${CACHE:?CACHE=<labeled cache>}"
for i in $(seq 1 "${PAIRS:-4}"); do
  for v in old new; do
    if [ "$v" = old ]; then b=$OLD; else b=$NEW; fi
    echo "== $v run $i; $(uptime)"
    "$b/train_step_bench" --cache="$CACHE" --batch=32 --threads=1 --steps="${STEPS:-6}" \
      --warmup=1 --pretext=all 2>&1 | grep "^ssli"
  done
done
