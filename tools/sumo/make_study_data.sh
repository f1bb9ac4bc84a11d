#!/usr/bin/env bash
# Makes the ablation study's SUMO data set (results/README.md):
#   data/study/train  25000 scenes, seed 11  (~80 % curated interactive)
#   data/study/val     3000 scenes, seed 12
#   data/study/maps    SUMO_GRID.xml, SUMO_PRIORITY.xml, SUMO_ARTERIAL.xml
# Deterministic: the same command gives byte-identical files. Resumable by
# split: a finished split leaves <split>/.complete and is not made again.
# About half an hour on 2 cores (almost all of it inside `sumo`).
#
#   tools/sumo/make_study_data.sh [--ssli=PATH] [--out=DIR] [--threads=N]
#                                 [--train_scenes=N] [--val_scenes=N]
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
ssli="$root/build/bin/ssli"
out="$root/data/study"
jobs=2
train_scenes=25000
val_scenes=3000
for arg in "$@"; do
  case "$arg" in
    --ssli=*) ssli="${arg#--ssli=}" ;;
    --out=*) out="${arg#--out=}" ;;
    --threads=*) jobs="${arg#--threads=}" ;;
    --train_scenes=*) train_scenes="${arg#--train_scenes=}" ;;
    --val_scenes=*) val_scenes="${arg#--val_scenes=}" ;;
    *) echo "usage: $0 [--ssli=PATH] [--out=DIR] [--threads=N] [--train_scenes=N] [--val_scenes=N]" >&2
       exit 2 ;;
  esac
done
if [ ! -x "$ssli" ]; then
  echo "$0: no ssli binary at $ssli (build it, or pass --ssli=PATH)" >&2
  exit 1
fi
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"

generate() {  # split seed scenes
  local marker="$out/$1/.complete"
  local want="seed=$2 scenes=$3"
  if [ -f "$marker" ] && [ "$(cat "$marker")" = "$want" ]; then
    echo "$out/$1: complete ($want)"
    return
  fi
  "$ssli" generate --out="$out" --network=all --split="$1" --seed="$2" --scenes="$3" \
    --threads="$jobs" --overwrite
  echo "$want" > "$marker"
}

start=$(date +%s)
generate train 11 "$train_scenes"
generate val 12 "$val_scenes"
echo "study data in $out ($(( $(date +%s) - start )) s)"
