#!/usr/bin/env bash
# ssli (nets/) versus its PyTorch twin (bench/pytorch/ssli_twin.py), side by
# side on the same batch of 32 scenes: training step (forward + loss +
# backward, no optimiser) and inference throughput in scenes/s, peak memory.
#
#   BUILD_DIR=build-nets bench/compare_pytorch.sh            # synthetic scenes
#   CACHE=/path/train.cache bench/compare_pytorch.sh         # SUMO scenes from a dataset cache
#   STEPS=4 WARMUP=2 ROUNDS=2 PRETEXT=1 bench/compare_pytorch.sh
#   PRECISIONS="f32 bf16" bench/compare_pytorch.sh           # default: bf16 too where native
#   ISA=AVX2 CACHE=... bench/compare_pytorch.sh              # both sides capped at AVX2
#
# The machine is shared by the team, so each side's configurations are run
# ROUNDS times, alternating ssli and PyTorch, and every configuration is
# judged by its fastest step over all rounds (the least disturbed one);
# medians and CPU times are printed too, cpu_parallelism= lines show how
# many cores were free when ssli started, and fma_peak lines the two cores'
# FMA rate before each side's block (what a VM's host left of them).
#
# ssli runs with 1 and 2 threads, intra-op (OpenMP inside kernels) and
# sharded (the batch split over threads). PyTorch runs in its plain
# configuration (system BLAS, default malloc; 1 and 2 torch threads) and in
# the best one known on this machine (docs/build_stack.md: glibc malloc
# tuned against page-fault churn, OpenBLAS with its own AVX-512 kernels,
# OpenBLAS on 1 or 2 threads, torch on 1 or 2 threads), plus oneDNN (mkldnn)
# layout for inference. Each precision is run on both sides: f32, and bf16
# (ssli --precision=bf16; PyTorch under torch.autocast("cpu", bfloat16)) when
# the CPU has native bf16. The last lines compare the best of each side at
# each precision:
#   train_step_speedup_vs_pytorch: X.XX        (f32)
#   inference_speedup_vs_pytorch: X.XX         (f32)
#   bf16_train_step_speedup_vs_pytorch: X.XX
#   bf16_inference_speedup_vs_pytorch: X.XX
# and the best training step's GEMM rate against the oneDNN roof of the same
# run (--gemm_rate: one product per thread, in cache; best of the rounds):
#   f32_train_step_gemm_rate: X GFLOP/s = Y % of the Z GFLOP/s roof
# ISA=AVX2 emulates an AVX2-only machine on an AVX-512 one: ssli runs with
# SSLI_MAX_CPU_ISA=AVX2 (its x86-64-v3 kernels, oneDNN capped at AVX2), PyTorch
# with ATEN_CPU_CAPABILITY=avx2 and ONEDNN_MAX_CPU_ISA=AVX2, and OpenBLAS with
# OPENBLAS_CORETYPE=Haswell on both sides; bf16 is then not native, so only
# f32 runs. The caches and clocks stay those of the machine it runs on.
# With CACHE, the step `ssli train --threads=1|2` itself runs too (f32;
# bench/train_command_bench: the trainer's objective, real losses, batch read
# from the cache, the sharded step for 2 threads), and one more line compares
# what users run:
#   ssli_train_command_speedup_vs_pytorch: X.XX
set -euo pipefail

ROOT=$(cd "$(dirname "$0")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-$ROOT/build}
BENCH=$BUILD_DIR/bench/nets_train_bench
COMMAND_BENCH=$BUILD_DIR/bench/train_command_bench
PYTHON=/usr/bin/python3  # Debian's python3-torch is importable only by the system python
STEPS=${STEPS:-4}
WARMUP=${WARMUP:-2}
ROUNDS=${ROUNDS:-2}
OPENBLAS_DIR=${OPENBLAS_DIR:-/usr/lib/x86_64-linux-gnu/openblas-pthread}
ISA=${ISA:-native}
case "$ISA" in
  native) isa_env=() ;;
  AVX2) isa_env=(SSLI_MAX_CPU_ISA=AVX2 ONEDNN_MAX_CPU_ISA=AVX2 DNNL_MAX_CPU_ISA=AVX2
                 ATEN_CPU_CAPABILITY=avx2) ;;
  *) echo "compare_pytorch.sh: ISA=$ISA: expected native or AVX2" >&2; exit 2 ;;
esac

if [[ ! -x "$BENCH" ]]; then
  echo "compare_pytorch.sh: $BENCH not found; build it: cmake --build $BUILD_DIR --target nets_train_bench" >&2
  exit 1
fi
if ! "$PYTHON" -c "import torch" 2>/dev/null; then
  echo "compare_pytorch.sh: $PYTHON cannot import torch (apt-get install python3-torch)" >&2
  exit 1
fi

work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
batch=$work/batch.bin
log=$work/log.txt
common=(--batch=32 --steps="$STEPS" --warmup="$WARMUP")
[[ -n "${CACHE:-}" ]] && common+=(--cache="$CACHE")
pretext=()
[[ "${PRETEXT:-0}" == 1 ]] && pretext=(--pretext)

echo "== isa: ISA=$ISA ${isa_env[*]}" | tee -a "$log"
echo "== batch"
env "${isa_env[@]}" "$BENCH" "${common[@]}" --steps=0 --export_batch="$batch" | tee -a "$log"
if [[ -z "${PRECISIONS:-}" ]]; then
  PRECISIONS=f32
  grep -q "bf16 native" "$log" && PRECISIONS="f32 bf16"
fi

# Both sides get the same BLAS environment: OpenBLAS may pick its own kernels
# (on a capped ISA: its Haswell ones), and the same ISA cap. (env takes its
# -u options before the assignments.)
free_blas=(-u OPENBLAS_CORETYPE -u OPENBLAS_L2_SIZE)
[[ $ISA == AVX2 ]] && isa_env+=(OPENBLAS_CORETYPE=Haswell)
free_blas+=("${isa_env[@]}")
plain_env=(-u MALLOC_MMAP_MAX_ -u MALLOC_TRIM_THRESHOLD_ -u MALLOC_TOP_PAD_ "${isa_env[@]}")
tuned_env=("${free_blas[@]}" MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=68719476736
           MALLOC_TOP_PAD_=1073741824 LD_LIBRARY_PATH="$OPENBLAS_DIR")

twin() {  # twin <label> <env arguments...> -- <twin_bench arguments...>
  local label=$1
  shift
  local envs=()
  while [[ $1 != -- ]]; do envs+=("$1"); shift; done
  shift
  echo "-- torch config=$label"
  env "${envs[@]}" "$PYTHON" "$ROOT/bench/pytorch/twin_bench.py" "$batch" --steps "$STEPS" \
    --warmup "$WARMUP" "${pretext[@]}" "$@" | sed "s/^torch /torch config=$label /" | tee -a "$log"
}

# The machine's FMA peak just before each side's block (bench/fma_peak_bench):
# a VM's host can slow the cores for minutes while both look free to
# cpu_parallelism (seen on a 2-vCPU Zen 4: 109.6-134.1 GFLOP/s on two cores
# a minute apart), which these lines show per block.
peak() {  # peak <label>
  if [[ -x "$BUILD_DIR/bench/fma_peak_bench" ]]; then
    "$BUILD_DIR/bench/fma_peak_bench" --seconds=0.3 | grep "threads=2" | sed "s/^/$1 /" |
      tee -a "$log"
  fi
}

for round in $(seq "$ROUNDS"); do
  for precision in $PRECISIONS; do
    echo "== round $round: ssli precision=$precision"
    peak "ssli round=$round"
    env "${free_blas[@]}" "$BENCH" "${common[@]}" "${pretext[@]}" --threads=1,2 \
      --parallel=intra,shards --precision="$precision" --gemm_rate | tee -a "$log"
    if [[ $precision == f32 && -n "${CACHE:-}" && -x "$COMMAND_BENCH" ]]; then
      env "${free_blas[@]}" "$COMMAND_BENCH" --cache="$CACHE" --batch=32 --steps="$STEPS" \
        --warmup="$WARMUP" "${pretext[@]}" --threads=1,2 | tee -a "$log"
    fi
    echo "== round $round: pytorch precision=$precision"
    peak "torch round=$round"
    p=(--precision "$precision")
    # The plain configuration is slow and far from PyTorch's best: once.
    [[ $round == 1 ]] && twin plain "${plain_env[@]}" -- --threads 1,2 "${p[@]}"
    if [[ -e "$OPENBLAS_DIR/libblas.so.3" ]]; then
      twin tuned-openblas1 "${tuned_env[@]}" OPENBLAS_NUM_THREADS=1 -- --threads 1 "${p[@]}"
      twin tuned-openblas2 "${tuned_env[@]}" OPENBLAS_NUM_THREADS=2 -- --threads 1,2 "${p[@]}"
      twin tuned-mkldnn "${tuned_env[@]}" OPENBLAS_NUM_THREADS=1 -- --threads 1,2 --mode infer \
        --mkldnn "${p[@]}"
    else
      echo "compare_pytorch.sh: no OpenBLAS in $OPENBLAS_DIR (apt-get install libopenblas0-pthread)"
      twin tuned MALLOC_MMAP_MAX_=0 MALLOC_TRIM_THRESHOLD_=68719476736 MALLOC_TOP_PAD_=1073741824 \
        -- --threads 1,2 "${p[@]}"
    fi
  done
done

"$PYTHON" - "$log" <<'PYEOF'
import re
import sys

rows = []
parallelism = []
peaks = []  # "side:GFLOP/s" of the two-core FMA peak before each block
roof = {}  # precision -> the best rate of one product per thread (--gemm_rate)
for line in open(sys.argv[1]):
    fields = dict(re.findall(r"(\w+)=(\S+)", line))
    if line.startswith("ssli gemm ") and fields.get("parallel") == "shards" and "precision" in fields:
        p = fields["precision"]
        roof[p] = max(roof.get(p, 0.0), float(fields["gflop_per_s"]))
    if line.startswith("ssli cpu_parallelism="):
        parallelism.append(fields["cpu_parallelism"])
    if " fma_peak " in line and "round" in fields:
        peaks.append(f"{line.split()[0]}:{fields['gflop_per_s']}")
    if line.startswith(("ssli mode=", "torch config=")) and "scenes_per_s" in fields:
        fields["side"] = line.split()[0]
        fields.setdefault("precision", "f32")
        rows.append(fields)

def label(r):
    if r["side"] == "ssli":
        return f"ssli {r['precision']} {r['parallel']} threads={r['threads']}"
    return f"torch {r['precision']} {r['config']} threads={r['threads']}"

print()
# The machine is shared: the fastest step of each run is the least disturbed
# measurement of its speed; medians are listed too.
for r in rows:
    r["best_scenes_per_s"] = int(r["batch"]) / (float(r["min_step_ms"]) / 1e3)
print("cpu_parallelism at each ssli start (2.0 = both cores free): " + " ".join(parallelism))
if peaks:
    print("two-core fma_peak before each block, GFLOP/s (a low one: the host slowed it): "
          + " ".join(peaks))
print(f"{'mode':6} {'configuration':39} {'scenes/s':>9} {'median/s':>9} {'min ms':>8} {'cpu ms':>8} "
      f"{'peak MB':>8}")
# One row per configuration: its fastest step over all rounds.
merged = {}
for r in rows:
    key = (r["side"], r["mode"], label(r))
    if key not in merged or r["best_scenes_per_s"] > merged[key]["best_scenes_per_s"]:
        merged[key] = r
rows = list(merged.values())
best = {}
command = None  # the fastest `ssli train` step (train_command_bench)
for r in rows:
    mem = r.get("tape_peak_mb") if r["side"] == "ssli" else r.get("step_rss_mb")
    print(f"{r['mode']:6} {label(r):39} {r['best_scenes_per_s']:9.2f} {float(r['scenes_per_s']):9.2f} "
          f"{float(r['min_step_ms']):8.1f} {float(r['cpu_ms']):8.1f} {float(mem):8.1f}")
    if r.get("parallel") == "ssli_train":
        if command is None or r["best_scenes_per_s"] > command["best_scenes_per_s"]:
            command = r
        continue
    key = (r["side"], r["mode"], r.get("precision", "f32"))
    if key not in best or r["best_scenes_per_s"] > best[key]["best_scenes_per_s"]:
        best[key] = r
print()
print("scenes/s from the fastest step, median/s from the median step; peak MB: ssli = tape "
      "arenas (values, adjoints, statistics), torch = process RSS growth during the steps")
precisions = sorted({r.get("precision", "f32") for r in rows}, key=lambda p: p != "f32")
for precision in precisions:
    for mode in ("train", "infer"):
        s, t = best.get(("ssli", mode, precision)), best.get(("torch", mode, precision))
        if s and t:
            print(f"best {precision} {mode}: {label(s)} {s['best_scenes_per_s']:.2f} scenes/s vs "
                  f"{label(t)} {t['best_scenes_per_s']:.2f} scenes/s")
s, t = best.get(("ssli", "train", "f32")), best.get(("torch", "train", "f32"))
if s and t:
    print(f"train_peak_memory_ratio_ssli_over_pytorch: "
          f"{float(s['tape_peak_mb']) / max(float(t['step_rss_mb']), 1e-9):.2f}")
# Best against best at the same precision (f32 lines keep their old names).
for precision in precisions:
    prefix = "" if precision == "f32" else precision + "_"
    for mode, name in (("train", "train_step"), ("infer", "inference")):
        s, t = best.get(("ssli", mode, precision)), best.get(("torch", mode, precision))
        if s and t:
            print(f"{prefix}{name}_speedup_vs_pytorch: "
                  f"{s['best_scenes_per_s'] / t['best_scenes_per_s']:.2f}")
# The step's GEMM work over its fastest time, against the oneDNN roof of
# the same run (one product per thread, in cache), measured in every round
# and judged by its best, as every other figure: a roof measured while the
# host slowed the cores is too low (seen on a 2-vCPU Zen 4: 111.5 GFLOP/s in
# one round against 153.8 alone), and a step above it says so.
for precision in precisions:
    s = best.get(("ssli", "train", precision))
    if s and precision in roof:
        rate = float(s["gemm_gflop_per_step"]) / (float(s["min_step_ms"]) / 1e3)
        share = 100 * rate / roof[precision]
        print(f"{precision}_train_step_gemm_rate: {rate:.1f} GFLOP/s = "
              f"{share:.0f} % of the {roof[precision]:.1f} GFLOP/s roof"
              + (" (above the roof: its measurement was disturbed, run again)"
                 if share > 100 else ""))
t = best.get(("torch", "train", "f32"))
if command and t:
    print(f"best ssli train command: {label(command)} {command['best_scenes_per_s']:.2f} scenes/s "
          f"vs {label(t)} {t['best_scenes_per_s']:.2f} scenes/s")
    print(f"ssli_train_command_speedup_vs_pytorch: "
          f"{command['best_scenes_per_s'] / t['best_scenes_per_s']:.2f}")
PYEOF
