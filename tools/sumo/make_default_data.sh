#!/usr/bin/env bash
# Makes the project's embedded default data set with SUMO (see data/README.md):
#   data/generated/train   2000 scenes, seed 1
#   data/generated/val      500 scenes, seed 2
#   data/generated/maps     SUMO_GRID.xml, SUMO_PRIORITY.xml, SUMO_ARTERIAL.xml
# Deterministic: the same command gives byte-identical files. A few minutes
# on 2 cores. Needs the ssli binary (default: build/bin/ssli) and SUMO 1.15
# (scripts/setup).
#
#   tools/sumo/make_default_data.sh [--ssli=PATH] [--out=DIR] [--threads=N] [--test]
#
# --test also makes data/generated/test (500 scenes, seed 3).
set -euo pipefail

root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
ssli="$root/build/bin/ssli"
out="$root/data/generated"
jobs=2
with_test=0
for arg in "$@"; do
  case "$arg" in
    --ssli=*) ssli="${arg#--ssli=}" ;;
    --out=*) out="${arg#--out=}" ;;
    --threads=*) jobs="${arg#--threads=}" ;;
    --test) with_test=1 ;;
    *) echo "usage: $0 [--ssli=PATH] [--out=DIR] [--threads=N] [--test]" >&2; exit 2 ;;
  esac
done
if [ ! -x "$ssli" ]; then
  echo "$0: no ssli binary at $ssli (build it, or pass --ssli=PATH)" >&2
  exit 1
fi
export SUMO_HOME="${SUMO_HOME:-/usr/share/sumo}"

generate() {  # split seed scenes
  "$ssli" generate --out="$out" --network=all --split="$1" --seed="$2" --scenes="$3" \
    --threads="$jobs" --overwrite
}

start=$(date +%s)
generate train 1 2000
generate val 2 500
if [ "$with_test" = 1 ]; then generate test 3 500; fi
echo "default data in $out ($(( $(date +%s) - start )) s)"
