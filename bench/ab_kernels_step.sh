#!/usr/bin/env bash
# A/B of the kernels library in the training step: the same nets_train_bench
# binary with two builds' kernels (LD_LIBRARY_PATH), interleaved old, new per
# configuration and round so that load noise falls on both alike; compare the
# fastest step of each (docs/kernels.md, "ReLU backward"):
#
#   flock /work/bench.lock bench/high_priority.sh bench/ab_kernels_step.sh \
#     BENCH OLD_KERNELS_DIR NEW_KERNELS_DIR CACHE [ROUNDS]
#
# BENCH: a nets_train_bench binary; *_KERNELS_DIR: <build>/nets/kernels of
# the two builds; CACHE: a labeled dataset cache (its first 32 scenes are the
# batch). ROUNDS defaults to 3. Configurations: 2 threads sharded bf16 and
# f32 training (the default shard count), 1 thread f32 training on one tape.
# Prints per run the fastest step, the CPU per step and gradient_fnv (the
# bits of the two libraries must match when the change claims to keep them).
set -euo pipefail
if [[ $# -lt 4 ]]; then
  sed -n '2,15p' "$0" >&2
  exit 2
fi
bench=$1 old=$2 new=$3 cache=$4
rounds=${5:-3}
for round in $(seq 1 "$rounds"); do
  for config in "2 shards bf16" "2 shards f32" "1 intra f32"; do
    read -r threads parallel precision <<<"$config"
    for side in old new; do
      lib=$old
      [[ $side == new ]] && lib=$new
      printf '%s r%s threads=%s %-6s %-4s ' "$side" "$round" "$threads" "$parallel" "$precision"
      LD_LIBRARY_PATH=$lib "$bench" --cache="$cache" --threads="$threads" --parallel="$parallel" \
        --steps=4 --warmup=1 --mode=train --precision="$precision" 2>&1 |
        grep '^ssli mode' | grep -oE 'min_step_ms=[0-9.]+|cpu_ms=[0-9.]+|gradient_fnv=[0-9a-f]+' |
        tr '\n' ' '
      echo
    done
  done
done
