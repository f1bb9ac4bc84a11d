#!/usr/bin/env bash
# Can A2A learn interaction at all? The full-size version of the ctest
# A2aLearnsInteractionTest: synthetic crossing scenes (tools/crossing_scenes.h:
# the target stops exactly when a crossing agent reaches the conflict point
# first), then `ssli train` of the baseline and of no-A2A from the same seed
# on the same batches, each scored by `ssli eval` on held-out scenes, and
# `ssli sensitivity` (removed / swapped other agents) for both.
# Resumable: finished steps are skipped. Prints one summary line per variant
# and writes OUT/summary.json.
#
#   bench/crossing_probe.sh [--ssli=PATH] [--out=DIR] [--train_scenes=N] [--steps=N]
#                           [--width=N] [--seed=S] [--threads=N]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
ssli="$root/build/bin/ssli"
out="$root/out/crossing_probe"
train_scenes=8000
val_scenes=1000
steps=3000
width=64
seed=1
threads=1
for arg in "$@"; do
  case "$arg" in
    --ssli=*) ssli="${arg#--ssli=}" ;;
    --out=*) out="${arg#--out=}" ;;
    --train_scenes=*) train_scenes="${arg#--train_scenes=}" ;;
    --steps=*) steps="${arg#--steps=}" ;;
    --width=*) width="${arg#--width=}" ;;
    --seed=*) seed="${arg#--seed=}" ;;
    --threads=*) threads="${arg#--threads=}" ;;
    *) echo "usage: $0 [--ssli=PATH] [--out=DIR] [--train_scenes=N] [--steps=N] [--width=N] [--seed=S] [--threads=N]" >&2
       exit 2 ;;
  esac
done
mkdir -p "$out"
for split in train val; do
  n=$train_scenes; s=101
  if [ "$split" = val ]; then n=$val_scenes; s=102; fi
  if [ ! -f "$out/$split.cache" ]; then
    "$ssli" generate --synthetic=crossing --out="$out/data" --split="$split" --scenes="$n" --seed="$s"
    "$ssli" cache --data="$out/data/$split" --out="$out/$split.cache" --threads=1
  fi
done
decay=$((steps * 8 / 9))
for variant in baseline no_a2a; do
  run="$out/runs/$variant.seed$seed"
  resume=()
  if [ -f "$run/last.ckpt" ]; then resume=(--resume); fi
  if [ ! -f "$run/.complete" ]; then
    /usr/bin/time -f "%e s wall, %U s user" "$ssli" train --train="$out/train.cache" --val="$out/val.cache" \
      --out="$run" --variant="$variant" --net_width="$width" --batch_size=32 --seed="$seed" \
      --epochs=100000 --max_steps="$steps" --lr_decay_step="$decay" --val_every=0 \
      --checkpoint_every=250 --log_every=50 --threads="$threads" "${resume[@]}"
    touch "$run/.complete"
  fi
  mkdir -p "$out/eval"
  "$ssli" eval --model="$run/last.ckpt" --data="$out/val.cache" --out="$out/eval/$variant" \
    --threads=1 --eval_scenes=false > "$out/eval/$variant.txt" 2>&1 || { cat "$out/eval/$variant.txt"; exit 1; }
  for edit in removed swapped; do
    "$ssli" sensitivity --checkpoint="$run/last.ckpt" --data="$out/val.cache" \
      --out="$out/sensitivity/$variant.$edit" --others="$edit" > /dev/null
  done
done
/usr/bin/python3 - "$out" <<'PY'
import json, sys
out = sys.argv[1]
summary = {}
for v in ("baseline", "no_a2a"):
    m = json.load(open(f"{out}/eval/{v}/metrics.json"))
    s = {e: json.load(open(f"{out}/sensitivity/{v}.{e}/context_sensitivity.json"))
         for e in ("removed", "swapped")}
    summary[v] = {"minFDE_6": m["minFDE_6"], "minFDE_1": m["minFDE_1"], "MR_6": m["MR_6"],
                  "endpoint_shift_removed_m": s["removed"]["endpoint_shift_m"]["mean"],
                  "endpoint_shift_swapped_m": s["swapped"]["endpoint_shift_m"]["mean"]}
    print(v, json.dumps(summary[v]))
json.dump(summary, open(f"{out}/summary.json", "w"), indent=2)
PY
