#!/usr/bin/env bash
# A build with MPI switched off (-DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON, as on a
# machine without Open MPI) still builds `ssli`, links no libmpi, and runs
# `ssli train` as one rank (solver/rank_group.h, docs/cluster.md) with the
# same checkpoint bytes as the MPI build's single-process run.
#
#   no_mpi_build_test.sh SSLI SOURCE_DIR NOMPI_BUILD_DIR CACHE [CCACHE]
#
# Only the `ssli` target is built. With CCACHE (the main build's compiler
# launcher) and NOMPI_BUILD_DIR beside the main build directory, every
# object but solver/rank_group.cc is a cache hit of the main build: MPI's
# headers and definitions are given to that one file only
# (solver/CMakeLists.txt).
set -euo pipefail
SSLI=$1 SRC=$2 DIR=$3 CACHE=$4 LAUNCHER=${5:-}
fail() { echo "FAIL: $*" >&2; exit 1; }
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
launcher=()
if [ -n "$LAUNCHER" ]; then
  launcher=(-DCMAKE_C_COMPILER_LAUNCHER="$LAUNCHER" -DCMAKE_CXX_COMPILER_LAUNCHER="$LAUNCHER")
  export CCACHE_BASEDIR="$SRC"
fi
WORK=$DIR.test  # logs and runs; a build* sibling, ignored by git
rm -rf "$WORK"
mkdir -p "$WORK"
if [ ! -f "$DIR/CMakeCache.txt" ]; then
  cmake -S "$SRC" -B "$DIR" "${generator[@]}" "${launcher[@]}" -DCMAKE_BUILD_TYPE=Release \
    -DCMAKE_DISABLE_FIND_PACKAGE_MPI=ON > "$WORK/configure.log" 2>&1 ||
    { cat "$WORK/configure.log"; fail "configure without MPI"; }
fi
cmake --build "$DIR" --target ssli -j2 > "$WORK/build.log" 2>&1 ||
  { tail -50 "$WORK/build.log"; fail "build of ssli without MPI"; }
NOMPI=$DIR/bin/ssli
# (The output first: grep -q would end the pipe early, and pipefail fail it.)
libraries=$(ldd "$NOMPI")
if grep -q libmpi <<< "$libraries"; then fail "the no-MPI ssli links libmpi"; fi
libraries=$(ldd "$SSLI")
grep -q libmpi <<< "$libraries" || echo "note: the main build has no MPI either"

FLAGS=(--train="$CACHE" --variant=baseline --pretext=all --epochs=2 --batch_size=2 --max_steps=3
       --seed=1 --threads=1 --net_width=16 --val_every=0)
"$NOMPI" train "${FLAGS[@]}" --out="$WORK/run" > "$WORK/nompi.txt" 2>&1 ||
  { cat "$WORK/nompi.txt"; fail "ssli train without MPI"; }
grep -q "1 rank x 1 thread" "$WORK/nompi.txt" || fail "the output does not name 1 rank x 1 thread"
grep -q "no MPI" "$WORK/nompi.txt" || fail "the output does not say there is no MPI"
grep -q "COMPLETED, 3 iterations" "$WORK/nompi.txt" || fail "the run did not complete"
mv "$WORK/run" "$WORK/nompi"
"$SSLI" train "${FLAGS[@]}" --out="$WORK/run" > "$WORK/mpi.txt" 2>&1 ||
  { cat "$WORK/mpi.txt"; fail "ssli train of the main build"; }
cmp "$WORK/nompi/last.ckpt" "$WORK/run/last.ckpt" || fail "last.ckpt differs from the main build's"
echo "no-MPI build: ssli links no libmpi, trains as 1 rank, same last.ckpt as the MPI build"
